/* firmware/nmea.c: 0183 checksums, sentence framing and field splitting. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "firmware/nmea.h"
#include "nmea_check.h"

static enum nmea_parse_result split(const char *s, struct nmea_fields *f) { return nmea_split(s, strlen(s), f); }

/* "$body*hh" with the checksum computed here. */
static const char *with_cs(const char *body, int lower)
{
    static char buf[128];
    snprintf(buf, sizeof buf, lower ? "$%s*%02x" : "$%s*%02X", body, nmea_check_xor(body));
    return buf;
}

static void test_checksum_known(void **state)
{
    (void)state;
    assert_int_equal(nmea_checksum("", 0), 0x00);
    assert_int_equal(nmea_checksum("A", 1), 0x41);
    assert_int_equal(nmea_checksum("AB", 2), 0x03);          /* 0x41 ^ 0x42 */
    assert_int_equal(nmea_checksum("ABC", 3), 0x40);         /* 0x03 ^ 0x43 */
    assert_int_equal(nmea_checksum("PMCL", 4), 0x50 ^ 0x4D ^ 0x43 ^ 0x4C);
    const char *body = "HCHDG,101.10,,,7.10,W";
    assert_int_equal(nmea_checksum(body, strlen(body)), nmea_check_xor(body));
    /* Length-bounded: only len bytes count. */
    assert_int_equal(nmea_checksum("ABZZZ", 2), 0x03);
}

static void test_begin_finish(void **state)
{
    (void)state;
    char buf[NMEA_MAX_SENTENCE + 1];
    struct text_buf t;
    text_init(&t, buf, sizeof buf);
    nmea_begin(&t, "PMCL,TEST");
    text_puts(&t, ",1,2");
    assert_int_equal(nmea_finish(&t), 1);
    char want[64];
    snprintf(want, sizeof want, "$PMCL,TEST,1,2*%02X\r\n", nmea_check_xor("PMCL,TEST,1,2"));
    assert_string_equal(buf, want);
    assert_null(nmea_check_sentence(buf, t.len));

    /* 82 characters exactly is fine; 83 is not. */
    char big[200], body[100];
    for (int n = 75; n <= 78; n++) {
        memset(body, 'A', (size_t)n);
        body[n] = '\0';
        text_init(&t, big, sizeof big);
        nmea_begin(&t, body);
        int ok = nmea_finish(&t);
        assert_int_equal(ok, n + 6 <= 82);
        if (ok) {
            assert_int_equal(t.len, (size_t)n + 6);
            assert_null(nmea_check_sentence(big, t.len));
        }
    }
    /* Overflow of the caller's buffer is reported. */
    text_init(&t, buf, 10);
    nmea_begin(&t, "HCHDG,1.00");
    assert_int_equal(nmea_finish(&t), 0);
}

static void test_split_plain(void **state)
{
    (void)state;
    struct nmea_fields f;
    assert_int_equal(split("$PMCL,SET,RATE,10", &f), NMEA_PARSE_OK);
    assert_int_equal(f.count, 4);
    assert_true(nmea_field_is(&f, 0, "PMCL"));
    assert_true(nmea_field_is(&f, 1, "SET"));
    assert_true(nmea_field_is(&f, 2, "RATE"));
    assert_true(nmea_field_is(&f, 3, "10"));
    assert_false(nmea_field_is(&f, 3, "1"));
    assert_false(nmea_field_is(&f, 3, "100"));
    assert_false(nmea_field_is(&f, 4, "10"));
    assert_false(nmea_field_is(&f, -1, "PMCL"));
    assert_int_equal(f.len[3], 2);
    assert_memory_equal(f.field[3], "10", 2);
}

static void test_split_checksum(void **state)
{
    (void)state;
    struct nmea_fields f;
    assert_int_equal(split(with_cs("PMCL,GET,RATE", 0), &f), NMEA_PARSE_OK);
    assert_int_equal(f.count, 3);
    assert_true(nmea_field_is(&f, 2, "RATE")); /* the checksum is not a field */
    assert_int_equal(split(with_cs("PMCL,GET,RATE", 1), &f), NMEA_PARSE_OK);

    char bad[64];
    snprintf(bad, sizeof bad, "$PMCL,GET,RATE*%02X", nmea_check_xor("PMCL,GET,RATE") ^ 0x01);
    assert_int_equal(split(bad, &f), NMEA_PARSE_BAD_CHECKSUM);
    assert_int_equal(split("$PMCL,GET,RATE*1", &f), NMEA_PARSE_BAD_CHECKSUM);
    assert_int_equal(split("$PMCL,GET,RATE*", &f), NMEA_PARSE_BAD_CHECKSUM);
    snprintf(bad, sizeof bad, "$PMCL,GET,RATE*%02X0", nmea_check_xor("PMCL,GET,RATE"));
    assert_int_equal(split(bad, &f), NMEA_PARSE_BAD_CHECKSUM);
    assert_int_equal(split("$PMCL,GET,RATE*G1", &f), NMEA_PARSE_BAD_CHECKSUM);
    assert_int_equal(split("$PMCL,GET,RATE* 1", &f), NMEA_PARSE_BAD_CHECKSUM);
    /* A '*' in the middle is not a checksum. */
    assert_int_equal(split("$PMCL,A*12,B", &f), NMEA_PARSE_BAD_CHECKSUM);
}

static void test_split_not_sentence(void **state)
{
    (void)state;
    struct nmea_fields f;
    assert_int_equal(split("PMCL,INFO", &f), NMEA_PARSE_NOT_SENTENCE);
    assert_int_equal(split("$", &f), NMEA_PARSE_NOT_SENTENCE);
    assert_int_equal(split("", &f), NMEA_PARSE_NOT_SENTENCE);
    assert_int_equal(split("!PMCL,INFO", &f), NMEA_PARSE_NOT_SENTENCE);
    enum nmea_parse_result r = split("$*00", &f);
    assert_true(r == NMEA_PARSE_NOT_SENTENCE);
}

static void test_split_empty_fields(void **state)
{
    (void)state;
    struct nmea_fields f;
    assert_int_equal(split("$PMCL,,A,,", &f), NMEA_PARSE_OK);
    assert_int_equal(f.count, 5);
    assert_int_equal(f.len[1], 0);
    assert_true(nmea_field_is(&f, 2, "A"));
    assert_int_equal(f.len[3], 0);
    assert_int_equal(f.len[4], 0);
    assert_true(nmea_field_is(&f, 4, ""));
    assert_int_equal(split("$HCHDG,,,,,", &f), NMEA_PARSE_OK);
    assert_int_equal(f.count, 6);
    assert_int_equal(split(with_cs("PMCL,,", 0), &f), NMEA_PARSE_OK);
    assert_int_equal(f.count, 3);
}

static void test_split_field_limit(void **state)
{
    (void)state;
    /* Exactly NMEA_MAX_FIELDS (address + 15) is fine, one more is not. */
    char line[128] = "$A";
    for (int i = 1; i < NMEA_MAX_FIELDS; i++) {
        char part[8];
        snprintf(part, sizeof part, ",%d", i);
        strcat(line, part);
    }
    struct nmea_fields f;
    assert_int_equal(split(line, &f), NMEA_PARSE_OK);
    assert_int_equal(f.count, NMEA_MAX_FIELDS);
    assert_true(nmea_field_is(&f, NMEA_MAX_FIELDS - 1, "15"));
    strcat(line, ",16");
    assert_int_equal(split(line, &f), NMEA_PARSE_TOO_MANY_FIELDS);
    assert_int_equal(split("$A,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,", &f), NMEA_PARSE_TOO_MANY_FIELDS);
    assert_int_equal(split(with_cs("A,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16", 0), &f), NMEA_PARSE_TOO_MANY_FIELDS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_checksum_known),     cmocka_unit_test(test_begin_finish),
        cmocka_unit_test(test_split_plain),        cmocka_unit_test(test_split_checksum),
        cmocka_unit_test(test_split_not_sentence), cmocka_unit_test(test_split_empty_fields),
        cmocka_unit_test(test_split_field_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
