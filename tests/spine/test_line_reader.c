/* firmware/line_reader.c: bytes to command lines (ICD §5). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "firmware/line_reader.h"

struct events {
    int ready, too_long, bad;
    char last[LINE_READER_MAX + 2];
};

static void feed(struct line_reader *r, const uint8_t *bytes, size_t n, struct events *e)
{
    for (size_t i = 0; i < n; i++) {
        switch (line_reader_feed(r, bytes[i])) {
        case LINE_READY:
            e->ready++;
            assert_true(strlen(r->buf) <= LINE_READER_MAX);
            strcpy(e->last, r->buf);
            break;
        case LINE_TOO_LONG: e->too_long++; break;
        case LINE_BAD_BYTES: e->bad++; break;
        case LINE_NONE: break;
        }
    }
}

static void feed_s(struct line_reader *r, const char *s, struct events *e)
{
    feed(r, (const uint8_t *)s, strlen(s), e);
}

static void test_line_endings(void **state)
{
    (void)state;
    const char *ends[] = {"\r", "\n", "\r\n"};
    for (int k = 0; k < 3; k++) {
        struct line_reader r;
        struct events e = {0};
        line_reader_init(&r);
        for (int n = 0; n < 3; n++) {
            feed_s(&r, "$PMCL,INFO", &e);
            assert_int_equal(e.ready, n); /* nothing before the line end */
            feed_s(&r, ends[k], &e);
            assert_int_equal(e.ready, n + 1);
            assert_string_equal(e.last, "$PMCL,INFO");
        }
        assert_int_equal(e.too_long + e.bad, 0);
    }
    /* LF CR (reversed) gives one line and one empty line: still one line. */
    struct line_reader r;
    struct events e = {0};
    line_reader_init(&r);
    feed_s(&r, "A\n\rB\r\n", &e);
    assert_int_equal(e.ready, 2);
    assert_string_equal(e.last, "B");
}

static void test_empty_lines(void **state)
{
    (void)state;
    struct line_reader r;
    struct events e = {0};
    line_reader_init(&r);
    feed_s(&r, "\r\n\r\n\n\n\r\r\r\n", &e);
    assert_int_equal(e.ready + e.too_long + e.bad, 0);
    feed_s(&r, "X\r\n\r\n", &e);
    assert_int_equal(e.ready, 1);
    assert_string_equal(e.last, "X");
    /* Blank-looking but not empty: a space is printable, so it is a line. */
    feed_s(&r, " \n", &e);
    assert_int_equal(e.ready, 2);
    assert_string_equal(e.last, " ");
}

static void test_length_limit(void **state)
{
    (void)state;
    char line[200];
    for (int len = LINE_READER_MAX - 1; len <= LINE_READER_MAX + 3; len++) {
        memset(line, 'A', (size_t)len);
        line[0] = '$';
        line[len] = '\0';
        struct line_reader r;
        struct events e = {0};
        line_reader_init(&r);
        feed_s(&r, line, &e);
        assert_int_equal(e.ready + e.too_long + e.bad, 0); /* reported at the end only */
        feed_s(&r, "\r\n", &e);
        if (len <= LINE_READER_MAX) {
            assert_int_equal(e.ready, 1);
            assert_int_equal(e.too_long, 0);
            assert_string_equal(e.last, line);
        } else {
            assert_int_equal(e.ready, 0);
            assert_int_equal(e.too_long, 1);
        }
        /* The next line is unaffected. */
        feed_s(&r, "$OK\r\n", &e);
        assert_string_equal(e.last, "$OK");
        assert_int_equal(e.too_long, len > LINE_READER_MAX);
    }
    assert_int_equal(LINE_READER_MAX, 80);
    /* A very long line (several buffers) is still one error. */
    struct line_reader r;
    struct events e = {0};
    line_reader_init(&r);
    for (int i = 0; i < 1000; i++) {
        feed_s(&r, "ABCDEFGHIJ", &e);
    }
    feed_s(&r, "\n", &e);
    assert_int_equal(e.too_long, 1);
    assert_int_equal(e.ready + e.bad, 0);
}

static void test_every_byte(void **state)
{
    (void)state;
    for (int b = 0; b < 256; b++) {
        if (b == '\r' || b == '\n') {
            continue;
        }
        struct line_reader r;
        struct events e = {0};
        line_reader_init(&r);
        uint8_t line[] = {'$', 'A', (uint8_t)b, 'B', (uint8_t)b, '\r', '\n'};
        feed(&r, line, sizeof line, &e);
        if (b >= 0x20 && b <= 0x7E) {
            assert_int_equal(e.ready, 1);
            assert_int_equal(e.bad, 0);
            char want[6] = {'$', 'A', (char)b, 'B', (char)b, '\0'};
            assert_string_equal(e.last, want);
        } else {
            assert_int_equal(e.ready, 0);
            assert_int_equal(e.bad, 1); /* once per line, not per byte */
        }
        assert_int_equal(e.too_long, 0);
        feed_s(&r, "$NEXT\n", &e);
        assert_string_equal(e.last, "$NEXT");
    }
    /* Only bad bytes, then a line end: one error. */
    struct line_reader r;
    struct events e = {0};
    line_reader_init(&r);
    uint8_t junk[] = {0x00, 0xFF, 0x1B, 0x80, 0x7F, '\n'};
    feed(&r, junk, sizeof junk, &e);
    assert_int_equal(e.bad, 1);
    assert_int_equal(e.ready, 0);
}

static void test_split_feeds(void **state)
{
    (void)state;
    struct line_reader r;
    struct events e = {0};
    line_reader_init(&r);
    const char *parts[] = {"$", "PM", "CL,S", "ET,RA", "TE", ",", "5", "*", "1", "A", "\r", "\n"};
    for (unsigned i = 0; i < sizeof parts / sizeof parts[0]; i++) {
        feed_s(&r, parts[i], &e);
        assert_int_equal(e.ready, i >= 10);
    }
    assert_string_equal(e.last, "$PMCL,SET,RATE,5*1A");
    assert_int_equal(e.ready, 1);
    /* Two lines in one feed. */
    feed_s(&r, "$A\r\n$B\r\n", &e);
    assert_int_equal(e.ready, 3);
    assert_string_equal(e.last, "$B");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_line_endings), cmocka_unit_test(test_empty_lines),
        cmocka_unit_test(test_length_limit), cmocka_unit_test(test_every_byte),
        cmocka_unit_test(test_split_feeds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
