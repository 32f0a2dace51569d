/*
 * test_line_source.c — the QEMU image's line reader must split lines exactly like
 * compass-sim's fgets() reader (host-sim/compass_sim_main.c), so both replays see the
 * same log: CR kept, last line without LF returned, and the same "too long" limit
 * (a line of cap-1 bytes or more is skipped). The source hands out few bytes per read
 * so lines straddle buffer refills.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "line_source.h"

struct mem_src {
    const char *data;
    size_t len;
    size_t pos;
    size_t max_per_read;
};

static long mem_read(void *src, uint8_t *buf, size_t cap)
{
    struct mem_src *m = src;
    size_t n = m->len - m->pos;
    if (n > cap) {
        n = cap;
    }
    if (n > m->max_per_read) {
        n = m->max_per_read;
    }
    memcpy(buf, m->data + m->pos, n);
    m->pos += n;
    return (long)n;
}

static struct line_source g_ls;

static void start(struct mem_src *m, const char *text, size_t per_read)
{
    m->data = text;
    m->len = strlen(text);
    m->pos = 0;
    m->max_per_read = per_read;
    line_source_init(&g_ls, mem_read, m);
}

static void expect_line(size_t cap, int want_rc, const char *want_text)
{
    char buf[64];
    memset(buf, 'Z', sizeof buf);
    int rc = line_source_next(&g_ls, buf, cap);
    assert_int_equal(rc, want_rc);
    if (want_rc >= 0) {
        assert_string_equal(buf, want_text);
    }
}

static void test_splits_lines_keeps_cr_and_unterminated_last(void **state)
{
    (void)state;
    static const size_t per_read[] = {1, 2, 3, 7, 1000};
    for (size_t k = 0; k < sizeof per_read / sizeof per_read[0]; k++) {
        struct mem_src m;
        start(&m, "t_s,a\r\n1,2\n\n# c\r\nlast", per_read[k]);
        expect_line(64, 6, "t_s,a\r");
        expect_line(64, 3, "1,2");
        expect_line(64, 0, "");
        expect_line(64, 4, "# c\r");
        expect_line(64, 4, "last");
        expect_line(64, -1, NULL);
        expect_line(64, -1, NULL); /* end stays end */
    }
}

static void test_empty_input_and_final_newline(void **state)
{
    (void)state;
    struct mem_src m;
    start(&m, "", 4);
    expect_line(64, -1, NULL);
    start(&m, "x\n", 4);
    expect_line(64, 1, "x");
    expect_line(64, -1, NULL); /* no phantom empty line after the last LF */
}

/* cap 8: fgets keeps 7 bytes, so a 6-byte line fits and a 7-byte one is "too long"
 * (fgets returns it without its LF). The skipped line is swallowed whole. */
static void test_too_long_limit_matches_fgets(void **state)
{
    (void)state;
    struct mem_src m;
    start(&m, "123456\n1234567\nabc\n12345678901234567890\nok", 3);
    expect_line(8, 6, "123456");
    expect_line(8, -2, NULL);
    expect_line(8, 3, "abc");
    expect_line(8, -2, NULL);
    expect_line(8, 2, "ok");
    expect_line(8, -1, NULL);
}

/* The same inputs through the real fgets() with compass-sim's rules, as the reference. */
static int fgets_reader(FILE *f, char *buf, size_t cap)
{
    if (!fgets(buf, (int)cap, f)) {
        return -1;
    }
    size_t n = strlen(buf);
    if (n > 0 && buf[n - 1] == '\n') {
        buf[--n] = '\0';
        return (int)n;
    }
    if (feof(f)) {
        return (int)n;
    }
    int c;
    while ((c = fgetc(f)) != EOF && c != '\n') {
    }
    return -2;
}

static void test_agrees_with_fgets_on_every_length(void **state)
{
    (void)state;
    char text[4096];
    size_t len = 0;
    /* Lines of length 0..20, with and without CR, and an unterminated tail. */
    for (int l = 0; l <= 20; l++) {
        for (int i = 0; i < l; i++) {
            text[len++] = (char)('a' + (i + l) % 26);
        }
        if (l % 3 == 0) {
            text[len++] = '\r';
        }
        text[len++] = '\n';
    }
    memcpy(text + len, "tail-without-lf", 15);
    len += 15;
    text[len] = '\0';

    for (size_t cap = 2; cap <= 24; cap++) {
        FILE *f = tmpfile();
        assert_non_null(f);
        fwrite(text, 1, len, f);
        rewind(f);
        struct mem_src m;
        start(&m, text, 5);
        for (;;) {
            char want[64], got[64];
            int rw = fgets_reader(f, want, cap);
            int rg = line_source_next(&g_ls, got, cap);
            assert_int_equal(rg, rw);
            if (rw >= 0) {
                assert_string_equal(got, want);
            }
            if (rw == -1) {
                break;
            }
        }
        fclose(f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_splits_lines_keeps_cr_and_unterminated_last),
        cmocka_unit_test(test_empty_input_and_final_newline),
        cmocka_unit_test(test_too_long_limit_matches_fgets),
        cmocka_unit_test(test_agrees_with_fgets_on_every_length),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
