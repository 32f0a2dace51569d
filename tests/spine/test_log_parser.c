/* host-sim/replay/log_parser.c: the ICD §2 sensor log. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "log_parser.h"

static enum log_line_kind line(struct log_parser *p, const char *s, struct log_row *row)
{
    const char *why = NULL;
    enum log_line_kind k = log_parser_line(p, s, strlen(s), row, &why);
    if (k == LOG_BAD_ROW || k == LOG_BAD_HEADER) {
        assert_non_null(why); /* every rejection says why */
        assert_true(strlen(why) > 0);
    }
    return k;
}

static const char *STD = "t_s,mag_x_uT,mag_y_uT,mag_z_uT,acc_x_g,acc_y_g,acc_z_g,temp_C";

static void test_standard(void **state)
{
    (void)state;
    struct log_parser p;
    struct log_row r;
    log_parser_init(&p);
    assert_int_equal(line(&p, STD, &r), LOG_HEADER);
    assert_int_equal(line(&p, "0.02,20.5,-3.25,40,0.01,-0.02,0.999,21.5", &r), LOG_ROW);
    assert_true(r.t_s == 0.02);
    assert_true(r.v[COL_MX] == 20.5 && r.v[COL_MY] == -3.25 && r.v[COL_MZ] == 40.0);
    assert_true(r.v[COL_AX] == 0.01 && r.v[COL_AY] == -0.02 && r.v[COL_AZ] == 0.999);
    assert_true(r.v[COL_TEMP] == 21.5);
    assert_int_equal(r.has_temp, 1);
    assert_string_equal(r.t_text, "0.02");
    /* Full double precision for times. */
    assert_int_equal(line(&p, "1000000.000001,1,2,3,0,0,1,20", &r), LOG_ROW);
    assert_true(r.t_s == 1000000.000001);
}

static void test_header_any_order_extra_columns(void **state)
{
    (void)state;
    struct log_parser p;
    struct log_row r;
    log_parser_init(&p);
    assert_int_equal(line(&p, "note,acc_z_g,temp_C,mag_z_uT,t_s,acc_x_g,mag_y_uT,extra,acc_y_g,mag_x_uT,more", &r),
                     LOG_HEADER);
    assert_int_equal(line(&p, "hello,1.0,25,43,5.5,0.1,-2,x,0.2,19,", &r), LOG_ROW);
    assert_true(r.t_s == 5.5 && r.v[COL_T] == 5.5);
    assert_true(r.v[COL_MX] == 19.0 && r.v[COL_MY] == -2.0 && r.v[COL_MZ] == 43.0);
    assert_true(r.v[COL_AX] == 0.1 && r.v[COL_AY] == 0.2 && r.v[COL_AZ] == 1.0);
    assert_true(r.v[COL_TEMP] == 25.0);
    /* Extra columns may hold anything, or be missing at the end of the row. */
    assert_int_equal(line(&p, "?,1.0,25,43,5.6,0.1,-2,not a number,0.2,19", &r), LOG_ROW);
}

static void test_comments_crlf_bom(void **state)
{
    (void)state;
    struct log_parser p;
    struct log_row r;
    log_parser_init(&p);
    assert_int_equal(line(&p, "# a comment before the header", &r), LOG_SKIP);
    assert_int_equal(line(&p, "", &r), LOG_SKIP);
    char hdr[128];
    snprintf(hdr, sizeof hdr, "\xEF\xBB\xBF%s\r", STD);
    assert_int_equal(line(&p, hdr, &r), LOG_HEADER);
    assert_int_equal(line(&p, "#t_s,comment,1,2,3", &r), LOG_SKIP);
    assert_int_equal(line(&p, "1.5,1,2,3,0,0,1,20\r", &r), LOG_ROW);
    assert_true(r.t_s == 1.5 && r.v[COL_TEMP] == 20.0);
    assert_string_equal(r.t_text, "1.5");
    assert_int_equal(line(&p, "\r", &r), LOG_SKIP);
    assert_int_equal(line(&p, "  # indented comment", &r), LOG_SKIP);
    assert_int_equal(line(&p, "1.6,1,2,3,0,0,1,20", &r), LOG_ROW);
}

static void test_missing_column(void **state)
{
    (void)state;
    const char *bad[] = {"t_s,mag_x_uT,mag_y_uT,mag_z_uT,acc_x_g,acc_y_g,temp_C",
                         "mag_x_uT,mag_y_uT,mag_z_uT,acc_x_g,acc_y_g,acc_z_g",
                         "t_s,mag_x_ut,mag_y_uT,mag_z_uT,acc_x_g,acc_y_g,acc_z_g", /* case matters */
                         "1,2,3,4,5,6,7,8", "t_s;mag_x_uT;mag_y_uT;mag_z_uT;acc_x_g;acc_y_g;acc_z_g"};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        struct log_parser p;
        struct log_row r;
        log_parser_init(&p);
        assert_int_equal(line(&p, bad[i], &r), LOG_BAD_HEADER);
    }
}

static void test_temp_optional(void **state)
{
    (void)state;
    struct log_parser p;
    struct log_row r;
    log_parser_init(&p);
    assert_int_equal(line(&p, "t_s,mag_x_uT,mag_y_uT,mag_z_uT,acc_x_g,acc_y_g,acc_z_g", &r), LOG_HEADER);
    assert_int_equal(line(&p, "0,1,2,3,0,0,1", &r), LOG_ROW);
    assert_int_equal(r.has_temp, 0);
    assert_true(r.v[COL_AZ] == 1.0);
}

static void test_bad_rows(void **state)
{
    (void)state;
    struct log_parser p;
    struct log_row r;
    log_parser_init(&p);
    assert_int_equal(line(&p, STD, &r), LOG_HEADER);
    assert_int_equal(line(&p, "1.0,1,2,3,0,0,1,20", &r), LOG_ROW);
    const char *bad[] = {
        "2.0,1,2,3,0,0,1",          /* missing field (temp) */
        "2.0,1,2,3,0,0",            /* missing fields */
        "2.0,1,,3,0,0,1,20",        /* empty field */
        "2.0,1,2,3,0,0,1,",         /* empty last field */
        "2.0,1,abc,3,0,0,1,20",     /* non-number */
        "2.0,1,2,3,0,0,1,20C",      /* trailing junk */
        "2.0,1,0x10,3,0,0,1,20",
        "2.0,nan,2,3,0,0,1,20",     /* NaN */
        "2.0,NaN,2,3,0,0,1,20",
        "2.0,1,inf,3,0,0,1,20",     /* inf */
        "2.0,1,2,-inf,0,0,1,20",
        "2.0,1,2,3,1e999,0,1,20",   /* overflows to inf */
        "nan,1,2,3,0,0,1,20",
        "0.5,1,2,3,0,0,1,20",       /* time going backwards */
        "1.0,1,2,3,0,0,1,20",       /* equal time */
        "2.0;1;2;3;0;0;1;20",
    };
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        enum log_line_kind k = line(&p, bad[i], &r);
        if (k != LOG_BAD_ROW) {
            print_error("accepted: %s\n", bad[i]);
        }
        assert_int_equal(k, LOG_BAD_ROW);
    }
    /* A bad row does not move the clock: the next good row after 1.0 is accepted. */
    assert_int_equal(line(&p, "1.01,1,2,3,0,0,1,20", &r), LOG_ROW);
    assert_true(r.t_s == 1.01);
    /* A rejected time-forward row does not advance it either. */
    assert_int_equal(line(&p, "5.0,1,x,3,0,0,1,20", &r), LOG_BAD_ROW);
    assert_int_equal(line(&p, "2.0,1,2,3,0,0,1,20", &r), LOG_ROW);
    /* Negative start times are fine (any start). */
    log_parser_init(&p);
    assert_int_equal(line(&p, STD, &r), LOG_HEADER);
    assert_int_equal(line(&p, "-10.5,1,2,3,0,0,1,20", &r), LOG_ROW);
    assert_int_equal(line(&p, "-10.4,1,2,3,0,0,1,20", &r), LOG_ROW);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_standard),       cmocka_unit_test(test_header_any_order_extra_columns),
        cmocka_unit_test(test_comments_crlf_bom), cmocka_unit_test(test_missing_column),
        cmocka_unit_test(test_temp_optional),  cmocka_unit_test(test_bad_rows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
