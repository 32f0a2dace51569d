/* The estimator in the firmware, through the real main loop on a fake board: SET/GET,FILTER
 * (old argument range kept, the gate as an optional second argument), the version-1
 * configuration record migrated at boot, $HCROT values, sign and V cases, and the heading a
 * sentence carries being the one at its latest sample during a turn. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fake_board.h"
#include "firmware/app.h"
#include "firmware/config.h"
#include "firmware/nmea.h"
#include "firmware/param_store.h"
#include "firmware/sentence_table.h"
#include "firmware/sentences.h"
#include "nmea_check.h"

static struct fake_board board;
static struct app app;
static uint64_t t_next_us;
static char boot_banner[128];

#define H_UT 20.0
#define Z_UT 40.0
#define D2R 0.017453292519943295

static void check_all(void)
{
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    int n = nmea_split_stream(board.tx, board.tx_len, lines, NMEA_CHECK_MAX_LINES);
    for (int i = 0; i < n; i++) {
        const char *why = nmea_check_sentence(lines[i].s, lines[i].len);
        if (why) {
            print_error("invalid sentence \"%.*s\": %s\n", (int)lines[i].len, lines[i].s, why);
        }
        assert_null(why);
    }
}

static void power_on(void)
{
    board.now_us = 0;
    board.sample_count = 0;
    board.rx_count = 0;
    fake_board_tx_clear(&board);
    app_init(&app, &board.hal);
    check_all();
    snprintf(boot_banner, sizeof boot_banner, "%.100s", board.tx);
    fake_board_tx_clear(&board);
    t_next_us = 1000000u;
}

static int setup(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    return 0;
}

static const char *cmd(const char *line)
{
    fake_board_tx_clear(&board);
    assert_true(fake_board_rx_line(&board, line));
    for (int i = 0; i < 8 && board.rx_count > 0; i++) {
        app_poll(&app);
    }
    app_poll(&app);
    check_all();
    return board.tx;
}

static void expect_body(const char *line, const char *body)
{
    char want[128];
    snprintf(want, sizeof want, "$%s*%02X\r\n", body, nmea_check_xor(body));
    const char *got = cmd(line);
    if (strcmp(got, want) != 0) {
        print_error("\"%s\" -> \"%s\", want \"%s\"\n", line, got, want);
    }
    assert_string_equal(got, want);
}

/* Level samples at 50 Hz, heading h0 + rate * t; returns the TX text. */
static double heading_now;
static const char *feed_turn(int n, double rate_dps)
{
    fake_board_tx_clear(&board);
    for (int i = 0; i < n; i++) {
        heading_now = fmod(heading_now + rate_dps * 0.02 + 360.0, 360.0);
        double c = cos(heading_now * D2R), s = sin(heading_now * D2R);
        struct hal_sample smp = fake_sample(t_next_us, H_UT * c, -H_UT * s, Z_UT, 0.0, 0.0, 1.0);
        t_next_us += 20000u;
        assert_true(fake_board_push_sample(&board, &smp));
        app_poll(&app);
    }
    check_all();
    return board.tx;
}

/* The last "$<addr>,<field>" of text: its first field as a number (NAN when empty) and the
 * next field's first character in *second. */
static double last_field(const char *text, const char *addr, char *second)
{
    char key[32];
    snprintf(key, sizeof key, "$%s,", addr);
    const char *last = NULL;
    for (const char *p = text; (p = strstr(p, key)) != NULL; p++) {
        last = p;
    }
    assert_non_null(last);
    const char *f = last + strlen(key);
    const char *comma = strchr(f, ',');
    assert_non_null(comma);
    if (second) {
        *second = comma[1];
    }
    return comma == f ? NAN : atof(f);
}

static void test_filter_commands(void **state)
{
    (void)state;
    expect_body("$PMCL,GET,FILTER", "PMCL,ACK,GET,FILTER,2.00,5.0");
    expect_body("$PMCL,SET,FILTER,1.0", "PMCL,ACK,SET,FILTER,1.0");
    expect_body("$PMCL,SET,FILTER,0", "PMCL,ACK,SET,FILTER,0");
    expect_body("$PMCL,SET,FILTER,10", "PMCL,ACK,SET,FILTER,10");
    expect_body("$PMCL,SET,FILTER,0.5,8", "PMCL,ACK,SET,FILTER,0.5,8");
    expect_body("$PMCL,GET,FILTER", "PMCL,ACK,GET,FILTER,0.50,8.0");
    const char *bad[] = {"$PMCL,SET,FILTER,10.5", "$PMCL,SET,FILTER,-1", "$PMCL,SET,FILTER,1,2.9",
                         "$PMCL,SET,FILTER,1,21", "$PMCL,SET,FILTER", "$PMCL,SET,FILTER,1,5,5",
                         "$PMCL,SET,FILTER,X"};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        expect_body(bad[i], "PMCL,ERR,3,FILTER_0_TO_10_S_GATE_3_TO_20");
    }
    expect_body("$PMCL,GET,FILTER", "PMCL,ACK,GET,FILTER,0.50,8.0");
    expect_body("$PMCL,SET,OUTPUT,ROT,HDG", "PMCL,ACK,SET,OUTPUT,ROT,HDG");
    expect_body("$PMCL,GET,OUTPUT", "PMCL,ACK,GET,OUTPUT,HDG,ROT");
    expect_body("$PMCL,SET,OUTPUT,HCROT", "PMCL,ACK,SET,OUTPUT,HCROT");
}

/* A version-1 record as the previous firmware stored it: struct config up to decl. */
static void save_v1(uint16_t rate_hz, float filter_s)
{
    struct config c;
    config_defaults(&c);
    c.rate_hz = rate_hz;
    c.filter_s = filter_s;
    assert_int_equal(param_store_save(&board.hal, PARAM_AREA_CONFIG, CONFIG_RECORD_KIND, 1u, &c, 56u), HAL_OK);
}

static void test_v1_config_migrated(void **state)
{
    (void)state;
    save_v1(5, 0.0f); /* the old default: low-pass off */
    power_on();
    assert_non_null(strstr(boot_banner, ",CFG,OK,"));
    expect_body("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,5");
    expect_body("$PMCL,GET,FILTER", "PMCL,ACK,GET,FILTER,2.00,5.0"); /* now on */
    save_v1(2, 3.0f);
    power_on();
    expect_body("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,2");
    expect_body("$PMCL,GET,FILTER", "PMCL,ACK,GET,FILTER,3.00,5.0");
    /* SAVE writes version 2, which loads as such */
    expect_body("$PMCL,SET,FILTER,4,6", "PMCL,ACK,SET,FILTER,4,6");
    expect_body("$PMCL,SAVE", "PMCL,ACK,SAVE");
    power_on();
    assert_non_null(strstr(boot_banner, ",CFG,OK,"));
    expect_body("$PMCL,GET,FILTER", "PMCL,ACK,GET,FILTER,4.00,6.0");
    /* a version-1 record with an out-of-range field is still refused */
    save_v1(51, 0.0f);
    power_on();
    assert_non_null(strstr(boot_banner, ",CFG,CORRUPT,"));
    expect_body("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,10");
}

/* Heading error of the next output against the heading of the sample that triggered it. */
static double next_output_heading_err(double rate_dps)
{
    for (int i = 0; i < 10; i++) {
        feed_turn(1, rate_dps);
        if (strstr(board.tx, "$HCHDG,")) {
            double d = fmod(last_field(board.tx, "HCHDG", NULL) - heading_now + 540.0, 360.0) - 180.0;
            return fabs(d);
        }
    }
    fail_msg("no output");
    return 1e9;
}

static void test_rot_values_and_sign(void **state)
{
    (void)state;
    expect_body("$PMCL,SET,OUTPUT,HDG,ROT", "PMCL,ACK,SET,OUTPUT,HDG,ROT");
    heading_now = 350.0;
    char st = 0;
    feed_turn(100, 10.0); /* 2 s starboard at 10 deg/s across 0/360 */
    assert_true(fabs(last_field(board.tx, "HCROT", &st) - 600.0) < 0.5);
    assert_int_equal(st, 'A');
    /* the heading sent is the one at the latest sample (no lag) */
    assert_true(next_output_heading_err(10.0) < 0.02);
    feed_turn(100, -3.0); /* to port */
    assert_true(fabs(last_field(board.tx, "HCROT", &st) + 180.0) < 0.5);
    assert_int_equal(st, 'A');
    assert_true(next_output_heading_err(-3.0) < 0.02);
    feed_turn(100, 0.0); /* stopped: the rate goes to zero, the heading does not run on */
    assert_true(fabs(last_field(board.tx, "HCROT", &st)) < 0.5);
    assert_true(next_output_heading_err(0.0) < 0.02);
}

static void test_rot_invalid_cases(void **state)
{
    (void)state;
    expect_body("$PMCL,SET,OUTPUT,ROT", "PMCL,ACK,SET,OUTPUT,ROT");
    heading_now = 20.0;
    feed_turn(20, 5.0);
    char st = 0;
    (void)last_field(board.tx, "HCROT", &st);
    assert_int_equal(st, 'A');
    /* calibration collecting: V */
    cmd("$PMCL,CAL,START,PLANE_POINTS");
    feed_turn(20, 5.0);
    assert_true(strstr(board.tx, "$HCROT,,V*") != NULL);
    assert_null(strstr(board.tx, ",A*"));
    cmd("$PMCL,CAL,ABORT");
    feed_turn(20, 5.0);
    (void)last_field(board.tx, "HCROT", &st);
    assert_int_equal(st, 'A');
    /* near vertical (gravity along X): heading undefined, V with an empty rate */
    fake_board_tx_clear(&board);
    for (int i = 0; i < 20; i++) {
        struct hal_sample smp = fake_sample(t_next_us, 0.0, H_UT, Z_UT, 1.0, 0.0, 0.0);
        t_next_us += 20000u;
        assert_true(fake_board_push_sample(&board, &smp));
        app_poll(&app);
    }
    check_all();
    assert_true(strstr(board.tx, "$HCROT,,V*") != NULL);
    assert_null(strstr(board.tx, ",A*"));
    /* a sensor fault (no valid accelerometer): V */
    fake_board_tx_clear(&board);
    for (int i = 0; i < 20; i++) {
        struct hal_sample smp = fake_sample(t_next_us, H_UT, 0.0, Z_UT, 0.0, 0.0, 1.0);
        smp.flags &= (uint32_t)~HAL_SAMPLE_ACC_OK;
        t_next_us += 20000u;
        assert_true(fake_board_push_sample(&board, &smp));
        app_poll(&app);
    }
    check_all();
    assert_true(strstr(board.tx, "$HCROT,,V*") != NULL);
    assert_null(strstr(board.tx, ",A*"));
}

/* $HCROT on its own: the worst case is SENTENCE_MAX_ROT, rounding never makes "-0.00". */
static void test_rot_sentence_format(void **state)
{
    (void)state;
    struct output_frame f;
    memset(&f, 0, sizeof f);
    char buf[NMEA_MAX_SENTENCE + 1];
    f.rot_valid = 1;
    f.rot_dpm = -1e6f;
    size_t n = sentence_rot(&f, buf, sizeof buf);
    assert_int_equal(n, SENTENCE_MAX_ROT);
    assert_true(strncmp(buf, "$HCROT,-9999.99,A*", 18) == 0);
    f.rot_dpm = -0.004f;
    n = sentence_rot(&f, buf, sizeof buf);
    assert_true(strncmp(buf, "$HCROT,0.00,A*", 14) == 0);
    f.rot_dpm = 1234.567f;
    n = sentence_rot(&f, buf, sizeof buf);
    assert_true(strncmp(buf, "$HCROT,1234.57,A*", 17) == 0);
    f.rot_valid = 0;
    n = sentence_rot(&f, buf, sizeof buf);
    assert_true(strncmp(buf, "$HCROT,,V*", 10) == 0);
    assert_null(nmea_check_sentence(buf, n));
    /* the table: every bit once, bit 7 left for STATUS, ROT after TMP on the wire */
    unsigned all = 0;
    for (unsigned i = 0; i < SENTENCE_COUNT; i++) {
        assert_int_equal(all & sentence_table[i].bit, 0);
        all |= sentence_table[i].bit;
    }
    assert_int_equal(all, OUT_ALL_MASK);
    assert_int_equal(all & (1u << 7), 0);
    assert_int_equal(sentence_table[SENTENCE_COUNT - 1].bit, OUT_ROT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_filter_commands, setup),
        cmocka_unit_test_setup(test_v1_config_migrated, setup),
        cmocka_unit_test_setup(test_rot_values_and_sign, setup),
        cmocka_unit_test_setup(test_rot_invalid_cases, setup),
        cmocka_unit_test(test_rot_sentence_format),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
