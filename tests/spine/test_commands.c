/* The ICD §5 command set and the output scheduler, driven through the real main loop
 * (app_init / app_poll) on a fake board: serial bytes in, serial bytes out, samples in. */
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
#include "firmware/onsite_record.h"
#include "firmware/param_store.h"
#include "nmea_check.h"
#include "ref_math.h"

static struct fake_board board;
static struct app app;
static uint64_t t_next_us;
static char boot_banner[128];

#define H_UT 20.0
#define Z_UT 40.0

/* Validates every sentence in the TX capture; returns how many. */
static int check_all(struct nmea_line *lines)
{
    int n = nmea_split_stream(board.tx, board.tx_len, lines, NMEA_CHECK_MAX_LINES);
    for (int i = 0; i < n; i++) {
        const char *why = nmea_check_sentence(lines[i].s, lines[i].len);
        if (why) {
            print_error("invalid sentence \"%.*s\": %s\n", (int)lines[i].len, lines[i].s, why);
        }
        assert_null(why);
    }
    return n;
}

static void power_on(void)
{
    board.now_us = 0;
    board.sample_count = 0;
    board.rx_count = 0;
    fake_board_tx_clear(&board);
    app_init(&app, &board.hal);
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    assert_int_equal(check_all(lines), 1);
    snprintf(boot_banner, sizeof boot_banner, "%.*s", (int)lines[0].len - 5, lines[0].s);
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

/* Send one line (CR LF added), run the loop, return the TX text (all checked). */
static const char *cmd(const char *line)
{
    fake_board_tx_clear(&board);
    assert_true(fake_board_rx_line(&board, line));
    for (int i = 0; i < 8 && board.rx_count > 0; i++) {
        app_poll(&app);
    }
    app_poll(&app);
    assert_int_equal(board.rx_count, 0);
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    check_all(lines);
    return board.tx;
}

/* Exactly one sentence came back and its body (between '$' and '*') is `body`. */
static void expect_reply(const char *line, const char *body)
{
    cmd(line);
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    int n = check_all(lines);
    char want[128];
    snprintf(want, sizeof want, "$%s*%02X\r\n", body, nmea_check_xor(body));
    if (n != 1 || strcmp(board.tx, want) != 0) {
        print_error("\"%s\" -> \"%s\", want \"%s\"\n", line, board.tx, want);
    }
    assert_int_equal(n, 1);
    assert_string_equal(board.tx, want);
}

/* INFO: exactly three sentences, identity, calibration state, counters. */
static void expect_info(const char *line)
{
    static const char *const prefixes[3] = {"$PMCL,INFO,MCL601-FW,", "$PMCL,INFO,CAL,", "$PMCL,INFO,CNT,"};
    cmd(line);
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    int n = check_all(lines);
    if (n != 3) {
        print_error("\"%s\" -> \"%s\", want 3 INFO sentences\n", line, board.tx);
    }
    assert_int_equal(n, 3);
    const char *p = board.tx;
    for (int i = 0; i < 3; i++) {
        assert_true(strncmp(p, prefixes[i], strlen(prefixes[i])) == 0);
        p = strstr(p, "\r\n");
        assert_non_null(p);
        p += 2;
    }
}

/* Exactly one sentence, starting with "$<prefix>". */
static void expect_prefix(const char *line, const char *prefix)
{
    cmd(line);
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    int n = check_all(lines);
    if (n != 1 || strncmp(board.tx + 1, prefix, strlen(prefix)) != 0) {
        print_error("\"%s\" -> \"%s\", want one \"$%s...\"\n", line, board.tx, prefix);
    }
    assert_int_equal(n, 1);
    assert_true(strncmp(board.tx + 1, prefix, strlen(prefix)) == 0);
}

static const char *with_cs(const char *body, unsigned flip, int lower)
{
    static char buf[128];
    snprintf(buf, sizeof buf, lower ? "$%s*%02x" : "$%s*%02X", body, nmea_check_xor(body) ^ flip);
    return buf;
}

/* ---- samples ---- */

static struct hal_sample level_sample(uint64_t t_us, double heading_deg)
{
    double c = cos(heading_deg * REF_D2R), s = sin(heading_deg * REF_D2R);
    return fake_sample(t_us, H_UT * c, -H_UT * s, Z_UT, 0.0, 0.0, 1.0);
}

/* Feed n samples at `hz`, one poll each; returns the TX text produced. */
static const char *feed_level(int n, double hz, double heading_deg)
{
    fake_board_tx_clear(&board);
    uint64_t dt = (uint64_t)llround(1e6 / hz);
    for (int i = 0; i < n; i++) {
        struct hal_sample s = level_sample(t_next_us, heading_deg);
        t_next_us += dt;
        assert_true(fake_board_push_sample(&board, &s));
        app_poll(&app);
    }
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    check_all(lines);
    return board.tx;
}

/* Number of lines starting with "$<addr>," in text. */
static int count_lines(const char *text, const char *addr)
{
    int n = 0;
    char key[32];
    snprintf(key, sizeof key, "$%s,", addr);
    for (const char *p = text; (p = strstr(p, key)) != NULL; p++) {
        if (p == text || p[-1] == '\n') {
            n++;
        }
    }
    return n;
}

/* First numeric field after "$<addr>," in the LAST such line of text (the first output
 * after a change may still average samples from before it); NAN when missing/empty. */
static double first_value(const char *text, const char *addr)
{
    char key[32];
    snprintf(key, sizeof key, "$%s,", addr);
    const char *p = NULL;
    for (const char *q = text; (q = strstr(q, key)) != NULL; q++) {
        p = q;
    }
    if (!p || p[strlen(key)] == ',') {
        return NAN;
    }
    return strtod(p + strlen(key), NULL);
}

/* ---- tests ---- */

static void test_boot_banner_blank(void **state)
{
    (void)state;
    assert_true(strncmp(boot_banner, "$PMCL,BOOT,", 11) == 0);
    assert_non_null(strstr(boot_banner, ",CFG,BLANK,CAL,BLANK,FAC,BLANK"));
    assert_true(board.baud == 19200u); /* default line speed applied at boot */
}

static void test_checksum(void **state)
{
    (void)state;
    expect_prefix(with_cs("PMCL,GET,RATE", 0x01, 0), "PMCL,ERR,1,");
    expect_prefix(with_cs("PMCL,GET,RATE", 0x80, 0), "PMCL,ERR,1,");
    expect_prefix("$PMCL,GET,RATE*1", "PMCL,ERR,1,");
    expect_prefix("$PMCL,GET,RATE*123", "PMCL,ERR,1,");
    expect_reply(with_cs("PMCL,GET,RATE", 0, 0), "PMCL,ACK,GET,RATE,10");
    expect_reply(with_cs("PMCL,GET,RATE", 0, 1), "PMCL,ACK,GET,RATE,10"); /* lower-case hex */
    /* A bad checksum changes nothing. */
    expect_prefix(with_cs("PMCL,SET,RATE,5", 0x02, 0), "PMCL,ERR,1,");
    expect_reply("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,10");
}

static void test_unknown_words(void **state)
{
    (void)state;
    expect_prefix("$PMCL,FOO", "PMCL,ERR,2,");
    expect_prefix("$PMCL,info", "PMCL,ERR,2,"); /* case-sensitive */
    expect_prefix("$pmcl,INFO", "PMCL,ERR,2,");
    expect_prefix("$GPGGA,1,2,3", "PMCL,ERR,2,");
    expect_prefix("$PMCL", "PMCL,ERR,2,");
    expect_prefix("$PMCL,", "PMCL,ERR,2,");
    expect_prefix("$PMCL,SET,SPEED,5", "PMCL,ERR,3,");
}

static void test_bad_numbers(void **state)
{
    (void)state;
    const char *bad[] = {"$PMCL,SET,RATE,abc", "$PMCL,SET,RATE,5.5", "$PMCL,SET,RATE,0",  "$PMCL,SET,RATE,51",
                         "$PMCL,SET,RATE,-1",  "$PMCL,SET,RATE,",    "$PMCL,SET,RATE",    "$PMCL,SET,RATE,1,2",
                         "$PMCL,SET,RATE,0x5", "$PMCL,SET,RATE, 5",  "$PMCL,SET,RATE,99999999999",
                         "$PMCL,SET,DECL,1e999", "$PMCL,SET,DECL,nan", "$PMCL,SET,DECL,inf", "$PMCL,SET,DECL,181",
                         "$PMCL,SET,DECL,-180.5", "$PMCL,SET,DECL,", "$PMCL,SET,DECL,1.2.3",
                         "$PMCL,SET,BAUD,12345", "$PMCL,SET,BAUD,-19200", "$PMCL,SET,BAUD,19200.0",
                         "$PMCL,SET,DISTURB,0,3", "$PMCL,SET,DISTURB,5", "$PMCL,SET,DISTURB,5,nan"};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        expect_prefix(bad[i], "PMCL,ERR,3,");
    }
    /* Nothing changed. */
    expect_reply("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,10");
    expect_reply("$PMCL,GET,DECL", "PMCL,ACK,GET,DECL,OFF");
    expect_reply("$PMCL,GET,BAUD", "PMCL,ACK,GET,BAUD,19200");
    /* Too many fields. */
    expect_prefix("$PMCL,SET,OUTPUT,HDG,HDG,HDG,HDG,HDG,HDG,HDG,HDG,HDG,HDG,HDG,HDG,HDG,HDG", "PMCL,ERR,3,");
}

static void test_line_errors(void **state)
{
    (void)state;
    char line[200];
    /* Overlong: exactly one ERR, whatever the length. */
    for (int len = 81; len <= 190; len += 27) {
        memset(line, 'A', (size_t)len);
        memcpy(line, "$PMCL,INFO,", 11);
        line[len] = '\0';
        expect_prefix(line, "PMCL,ERR,4,");
    }
    /* 80 characters is still a line (here: an INFO with a bad argument). */
    memset(line, 'A', 80);
    memcpy(line, "$PMCL,INFO,", 11);
    line[80] = '\0';
    expect_prefix(line, "PMCL,ERR,3,");
    /* Not a sentence. */
    expect_prefix("hello", "PMCL,ERR,5,");
    expect_prefix("PMCL,INFO", "PMCL,ERR,5,");
    expect_prefix(" $PMCL,INFO", "PMCL,ERR,5,");
    expect_prefix("$", "PMCL,ERR,5,");
    /* Non-printable bytes: one ERR for the line. */
    const uint8_t junk[] = {'$', 'P', 0x01, 0xFF, 0x80, 'X', '\r', '\n'};
    fake_board_tx_clear(&board);
    fake_board_rx_bytes(&board, junk, sizeof junk);
    app_poll(&app);
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    assert_int_equal(check_all(lines), 1);
    assert_true(strncmp(board.tx, "$PMCL,ERR,5,", 12) == 0);
    /* Empty lines: nothing at all. */
    cmd("");
    assert_int_equal(board.tx_len, 0);
    fake_board_rx(&board, "\r\n\n\r\r\n");
    app_poll(&app);
    assert_int_equal(board.tx_len, 0);
    /* CR-only and LF-only line ends work like CR LF. */
    fake_board_rx(&board, "$PMCL,GET,RATE\r$PMCL,GET,BAUD\n");
    app_poll(&app);
    assert_int_equal(check_all(lines), 2);
    assert_non_null(strstr(board.tx, "ACK,GET,RATE,10*"));
    assert_non_null(strstr(board.tx, "ACK,GET,BAUD,19200*"));
}

static void test_rate_bandwidth(void **state)
{
    (void)state;
    expect_reply("$PMCL,SET,RATE,5", "PMCL,ACK,SET,RATE,5");
    expect_reply("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,5");
    expect_reply("$PMCL,SET,RATE,1", "PMCL,ACK,SET,RATE,1");
    expect_reply("$PMCL,SET,RATE,10", "PMCL,ACK,SET,RATE,10");
    /* The default four sentences (~134 bytes) at 50 Hz need 6.7 kB/s; 19200 8N1 carries
     * 1.92 kB/s. */
    expect_prefix("$PMCL,SET,RATE,50", "PMCL,ERR,7,");
    expect_reply("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,10");
    /* At 115200 (11.52 kB/s) it fits. The ACK goes out at the old speed, then the switch. */
    expect_reply("$PMCL,SET,BAUD,115200", "PMCL,ACK,SET,BAUD,115200");
    assert_int_equal(board.baud, 115200u);
    expect_reply("$PMCL,SET,RATE,50", "PMCL,ACK,SET,RATE,50");
    expect_reply("$PMCL,GET,BAUD", "PMCL,ACK,GET,BAUD,115200");
    /* Going back down to 4800 at 50 Hz is refused, and the speed stays. */
    expect_prefix("$PMCL,SET,BAUD,4800", "PMCL,ERR,7,");
    assert_int_equal(board.baud, 115200u);
    expect_reply("$PMCL,GET,BAUD", "PMCL,ACK,GET,BAUD,115200");
    /* Adding RAW at 50 Hz: 6.7 + 4.1 kB/s still fits 115200 at 90 %? 10.8 kB/s > 10.37: no. */
    expect_prefix("$PMCL,SET,OUTPUT,HDG,HDT,XDR,HPR,RAW", "PMCL,ERR,7,");
    expect_reply("$PMCL,GET,OUTPUT", "PMCL,ACK,GET,OUTPUT,HDG,HDT,XDR,HPR");
}

static void test_output_list(void **state)
{
    (void)state;
    expect_reply("$PMCL,GET,OUTPUT", "PMCL,ACK,GET,OUTPUT,HDG,HDT,XDR,HPR");
    expect_reply("$PMCL,SET,OUTPUT,RAW,HDG", "PMCL,ACK,SET,OUTPUT,RAW,HDG");
    expect_reply("$PMCL,GET,OUTPUT", "PMCL,ACK,GET,OUTPUT,HDG,RAW");
    const char *out = feed_level(60, 50.0, 45.0);
    assert_true(count_lines(out, "HCHDG") >= 10);
    assert_int_equal(count_lines(out, "HCHDG"), count_lines(out, "PMCL,RAW"));
    assert_int_equal(count_lines(out, "HCXDR") + count_lines(out, "PTNTHPR") + count_lines(out, "HCHDT"), 0);
    assert_true(fabs(first_value(out, "HCHDG") - 45.0) < 0.02);
    /* RAW carries the sensor-frame readings. */
    double c = cos(45.0 * REF_D2R);
    assert_true(fabs(first_value(out, "PMCL,RAW") - H_UT * c) < 0.002);

    expect_prefix("$PMCL,SET,OUTPUT,HDG,FOO", "PMCL,ERR,3,");
    expect_prefix("$PMCL,SET,OUTPUT", "PMCL,ERR,3,");
    expect_prefix("$PMCL,SET,OUTPUT,hdg", "PMCL,ERR,3,");
    expect_reply("$PMCL,GET,OUTPUT", "PMCL,ACK,GET,OUTPUT,HDG,RAW");
    expect_reply("$PMCL,SET,OUTPUT,NONE", "PMCL,ACK,SET,OUTPUT,NONE");
    expect_reply("$PMCL,GET,OUTPUT", "PMCL,ACK,GET,OUTPUT,NONE");
    out = feed_level(60, 50.0, 45.0);
    assert_int_equal(board.tx_len, 0);
    (void)out;
    expect_reply("$PMCL,SET,OUTPUT,HDM,XDR,HPR", "PMCL,ACK,SET,OUTPUT,HDM,XDR,HPR");
    out = feed_level(60, 50.0, 300.0);
    assert_true(count_lines(out, "HCHDM") >= 10);
    assert_true(fabs(first_value(out, "HCHDM") - 300.0) < 0.02);
    assert_true(fabs(first_value(out, "PTNTHPR") - 300.0) < 0.02);
    assert_int_equal(count_lines(out, "HCHDG"), 0);
}

static void test_decl(void **state)
{
    (void)state;
    const char *out = feed_level(30, 50.0, 100.0);
    assert_int_equal(count_lines(out, "HCHDT"), 0); /* no declination: no HDT */
    assert_non_null(strstr(out, "$HCHDG,100.00,,,,*"));
    expect_reply("$PMCL,SET,DECL,-3.5", "PMCL,ACK,SET,DECL,-3.5");
    expect_reply("$PMCL,GET,DECL", "PMCL,ACK,GET,DECL,MANUAL,-3.50");
    out = feed_level(30, 50.0, 100.0);
    assert_non_null(strstr(out, "$HCHDG,100.00,,,3.50,W*"));
    assert_non_null(strstr(out, "$HCHDT,96.50,T*"));
    assert_true(fabs(first_value(out, "PTNTHPR") - 96.5) < 0.011); /* true when known */
    expect_reply("$PMCL,SET,DECL,OFF", "PMCL,ACK,SET,DECL,OFF");
    out = feed_level(30, 50.0, 100.0);
    assert_int_equal(count_lines(out, "HCHDT"), 0);
}

static void test_mount(void **state)
{
    (void)state;
    expect_reply("$PMCL,GET,MOUNT", "PMCL,ACK,GET,MOUNT,+X,+Y,0");
    /* −Y is axis code 3; the axes perpendicular to it, in order, are +X −X +Z −Z: +Z is j=2,
     * so index 4·3 + 2 = 14. */
    expect_reply("$PMCL,SET,MOUNT,-Y,+Z", "PMCL,ACK,SET,MOUNT,-Y,+Z");
    expect_reply("$PMCL,GET,MOUNT", "PMCL,ACK,GET,MOUNT,-Y,+Z,14");
    expect_reply("$PMCL,SET,MOUNT,0", "PMCL,ACK,SET,MOUNT,0");
    expect_reply("$PMCL,GET,MOUNT", "PMCL,ACK,GET,MOUNT,+X,+Y,0");
    expect_reply("$PMCL,SET,MOUNT,14", "PMCL,ACK,SET,MOUNT,14");
    expect_reply("$PMCL,GET,MOUNT", "PMCL,ACK,GET,MOUNT,-Y,+Z,14");

    /* The compass X along carrier −Y, Y along +Z, so Z along −X: it reads a carrier vector
     * v as (−v.y, v.z, −v.x). A level carrier at heading 30 must be reported as such. */
    fake_board_tx_clear(&board);
    for (int i = 0; i < 30; i++) {
        double c = cos(30.0 * REF_D2R), s = sin(30.0 * REF_D2R);
        double mc[3] = {H_UT * c, -H_UT * s, Z_UT}, ac[3] = {0, 0, 1};
        struct hal_sample smp = fake_sample(t_next_us, -mc[1], mc[2], -mc[0], -ac[1], ac[2], -ac[0]);
        t_next_us += 20000u;
        fake_board_push_sample(&board, &smp);
        app_poll(&app);
    }
    assert_true(count_lines(board.tx, "HCHDG") >= 4);
    assert_true(fabs(first_value(board.tx, "HCHDG") - 30.0) < 0.02);
    assert_non_null(strstr(board.tx, "$HCXDR,A,0.00,D,PTCH,A,0.00,D,ROLL*"));

    const char *bad[] = {"$PMCL,SET,MOUNT,+X,-X", "$PMCL,SET,MOUNT,+Z,+Z", "$PMCL,SET,MOUNT,-Y,+Y",
                         "$PMCL,SET,MOUNT,24",    "$PMCL,SET,MOUNT,-1",    "$PMCL,SET,MOUNT,+X",
                         "$PMCL,SET,MOUNT,+W,+Y", "$PMCL,SET,MOUNT,x,y",   "$PMCL,SET,MOUNT,+X,+Y,+Z",
                         "$PMCL,SET,MOUNT"};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        expect_prefix(bad[i], "PMCL,ERR,3,");
    }
    expect_reply("$PMCL,GET,MOUNT", "PMCL,ACK,GET,MOUNT,-Y,+Z,14");
}

static void test_get(void **state)
{
    (void)state;
    expect_reply("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,10");
    expect_reply("$PMCL,GET,BAUD", "PMCL,ACK,GET,BAUD,19200");
    expect_reply("$PMCL,GET,DECL", "PMCL,ACK,GET,DECL,OFF");
    expect_prefix("$PMCL,GET,DISTURB", "PMCL,ACK,GET,DISTURB,");
    expect_prefix("$PMCL,GET,CAL", "PMCL,ACK,GET,CAL,NONE");
    expect_prefix("$PMCL,GET,FOO", "PMCL,ERR,3,");
    expect_prefix("$PMCL,GET", "PMCL,ERR,3,");
    expect_prefix("$PMCL,GET,RATE,BAUD", "PMCL,ERR,3,");
    expect_prefix("$PMCL,GET,rate", "PMCL,ERR,3,");
}

static void test_info(void **state)
{
    (void)state;
    expect_info("$PMCL,INFO");
    /* Version x.y.z and a build id; then a calibration summary and the factory state. */
    unsigned a, b, c;
    assert_int_equal(sscanf(board.tx, "$PMCL,INFO,MCL601-FW,%u.%u.%u,", &a, &b, &c), 3);
    assert_non_null(strstr(board.tx, "$PMCL,INFO,CAL,NONE,"));
    assert_non_null(strstr(board.tx, ",FAC,NOMINAL"));
    expect_info(with_cs("PMCL,INFO", 0, 0));
    expect_prefix("$PMCL,INFO,X", "PMCL,ERR,3,");
}

/* INFO's counters: samples read, sensor read errors, command lines, dropped output bytes,
 * counted since boot from what this test itself sent. */
static void test_info_counters(void **state)
{
    (void)state;
    power_on();
    feed_level(25, 50.0, 30.0);
    board.sensor_error_next = 3; /* the next three reads fail, then the queue is read */
    feed_level(10, 50.0, 30.0);
    expect_prefix("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,");
    expect_info("$PMCL,INFO");
    const char *cnt = strstr(board.tx, "$PMCL,INFO,CNT,");
    assert_non_null(cnt);
    unsigned samples, errors, lines, dropped;
    assert_int_equal(sscanf(cnt, "$PMCL,INFO,CNT,%u,%u,%u,%u*", &samples, &errors, &lines, &dropped), 4);
    assert_int_equal(samples, 35u);
    assert_int_equal(errors, 3u);
    assert_int_equal(lines, 2u); /* GET,RATE and INFO */
    assert_int_equal(dropped, 0u);
}

/* INFO after a stored on-site calibration with many points: INFO sentences within 82
 * characters (not an ERR instead). */
static void test_info_with_calibration(void **state)
{
    (void)state;
    struct onsite_record rec;
    onsite_record_none(&rec);
    rec.mode = ONSITE_SPACE_ROTATION;
    rec.points = 1500;
    rec.predicted_error_deg = 12.34f;
    rec.field_ut = 48.0f;
    rec.dip_deg = 60.0f;
    assert_true(onsite_record_valid(&rec));
    assert_int_equal(param_store_save(&board.hal, PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, ONSITE_RECORD_VERSION,
                                      &rec, sizeof rec), HAL_OK);
    power_on();
    assert_non_null(strstr(boot_banner, ",CAL,OK,"));
    expect_prefix("$PMCL,GET,CAL", "PMCL,ACK,GET,CAL,SPACE_ROTATION,1500,12.34");
    expect_info("$PMCL,INFO");
    assert_non_null(strstr(board.tx, ",CAL,SPACE_ROTATION,1500,12.34,"));
}

static void test_save_power_cycle(void **state)
{
    (void)state;
    expect_reply("$PMCL,SET,RATE,5", "PMCL,ACK,SET,RATE,5");
    expect_reply("$PMCL,SET,MOUNT,-Y,+Z", "PMCL,ACK,SET,MOUNT,-Y,+Z");
    expect_reply("$PMCL,SET,DECL,-3.5", "PMCL,ACK,SET,DECL,-3.5");
    expect_reply("$PMCL,SET,OUTPUT,HDG,HDT", "PMCL,ACK,SET,OUTPUT,HDG,HDT");
    expect_reply("$PMCL,SET,BAUD,38400", "PMCL,ACK,SET,BAUD,38400");
    expect_reply("$PMCL,SAVE", "PMCL,ACK,SAVE");
    expect_prefix("$PMCL,SAVE,NOW", "PMCL,ERR,3,");
    /* Changed after SAVE: lost at the power cycle. */
    expect_reply("$PMCL,SET,RATE,2", "PMCL,ACK,SET,RATE,2");

    power_on();
    assert_non_null(strstr(boot_banner, ",CFG,OK,"));
    assert_int_equal(board.baud, 38400u);
    expect_reply("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,5");
    expect_reply("$PMCL,GET,MOUNT", "PMCL,ACK,GET,MOUNT,-Y,+Z,14");
    expect_reply("$PMCL,GET,DECL", "PMCL,ACK,GET,DECL,MANUAL,-3.50");
    expect_reply("$PMCL,GET,OUTPUT", "PMCL,ACK,GET,OUTPUT,HDG,HDT");
    expect_reply("$PMCL,GET,BAUD", "PMCL,ACK,GET,BAUD,38400");

    /* Saving again and again keeps working (alternating pages) and the newest wins. */
    for (int r = 1; r <= 6; r++) {
        char line[40], body[40];
        snprintf(line, sizeof line, "$PMCL,SET,RATE,%d", r);
        snprintf(body, sizeof body, "PMCL,ACK,SET,RATE,%d", r);
        expect_reply(line, body);
        expect_reply("$PMCL,SAVE", "PMCL,ACK,SAVE");
    }
    power_on();
    expect_reply("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,6");
    assert_int_equal(board.flash.eprog_errors, 0);
}

static void test_corrupt_config_boots_defaults(void **state)
{
    (void)state;
    expect_reply("$PMCL,SET,RATE,5", "PMCL,ACK,SET,RATE,5");
    expect_reply("$PMCL,SAVE", "PMCL,ACK,SAVE");
    /* Flip one payload byte of the (only) config record: pages 4-5. */
    const uint32_t page = board.flash.nv.page_size;
    int flipped = 0;
    for (uint32_t pg = 4; pg <= 5 && !flipped; pg++) {
        uint8_t *p = board.flash.mem + pg * page;
        if (p[0] != 0xFF) {
            p[20] ^= 0x04;
            flipped = 1;
        }
    }
    assert_true(flipped);
    power_on();
    assert_non_null(strstr(boot_banner, ",CFG,CORRUPT,"));
    assert_non_null(strstr(boot_banner, ",CAL,BLANK,FAC,BLANK"));
    expect_reply("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,10");
    expect_reply("$PMCL,GET,MOUNT", "PMCL,ACK,GET,MOUNT,+X,+Y,0");
    /* Whole config area garbage: still boots with defaults. */
    memset(board.flash.mem + 4 * page, 0x00, 2 * page);
    power_on();
    assert_non_null(strstr(boot_banner, ",CFG,CORRUPT,"));
    expect_reply("$PMCL,GET,RATE", "PMCL,ACK,GET,RATE,10");
    /* And a SAVE repairs it. */
    expect_reply("$PMCL,SAVE", "PMCL,ACK,SAVE");
    power_on();
    assert_non_null(strstr(boot_banner, ",CFG,OK,"));
}

/* Headings alternating 359.9 / 0.1 average to 0, not 180. */
static void test_circular_average(void **state)
{
    (void)state;
    fake_board_tx_clear(&board);
    int outputs = 0;
    for (int i = 0; i < 200; i++) {
        struct hal_sample s = level_sample(t_next_us, (i % 2) ? 0.1 : 359.9);
        t_next_us += 20000u; /* 50 Hz samples, 10 Hz output: 5 per output */
        fake_board_push_sample(&board, &s);
        app_poll(&app);
    }
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    int n = check_all(lines);
    for (int i = 0; i < n; i++) {
        if (strncmp(lines[i].s, "$HCHDG,", 7) == 0) {
            double h = strtod(lines[i].s + 7, NULL);
            if (ref_angle_diff(h, 0.0) > 0.05) {
                print_error("mean heading %.*s\n", (int)lines[i].len - 2, lines[i].s);
            }
            assert_true(ref_angle_diff(h, 0.0) <= 0.05);
            outputs++;
        }
    }
    assert_true(outputs >= 38);
}

/* Samples at 50 Hz: outputs per simulated second at each rate. */
static int outputs_in_second(int rate_hz, double sample_hz)
{
    char line[40], body[40];
    snprintf(line, sizeof line, "$PMCL,SET,RATE,%d", rate_hz);
    snprintf(body, sizeof body, "PMCL,ACK,SET,RATE,%d", rate_hz);
    expect_reply(line, body);
    uint64_t dt = (uint64_t)llround(1e6 / sample_hz);
    const uint64_t t0 = t_next_us;
    int in_window = 0;
    while (t_next_us < t0 + 3000000u) {
        fake_board_tx_clear(&board);
        struct hal_sample s = level_sample(t_next_us, 77.0);
        fake_board_push_sample(&board, &s);
        app_poll(&app);
        int n = count_lines(board.tx, "HCHDG");
        /* The second second after the rate change: (t0 + 1 s, t0 + 2 s]. */
        if (t_next_us > t0 + 1000000u && t_next_us <= t0 + 2000000u) {
            in_window += n;
        }
        t_next_us += dt;
    }
    return in_window;
}

/* After SET,RATE the first output averages only samples taken at the new rate: half an
 * interval at heading 30°, the rate change, then heading 60°: the first HDG is 60.00, not
 * a mean of the two. */
static void test_rate_change_starts_clean_interval(void **state)
{
    (void)state;
    expect_reply("$PMCL,SET,OUTPUT,HDG", "PMCL,ACK,SET,OUTPUT,HDG");
    feed_level(60, 50.0, 30.0); /* 1.2 s at 10 Hz: 12 outputs, the 13th half collected */
    expect_reply("$PMCL,SET,RATE,5", "PMCL,ACK,SET,RATE,5");
    const char *tx = feed_level(25, 50.0, 60.0);
    const char *first = strstr(tx, "$HCHDG,");
    assert_non_null(first);
    assert_true(strncmp(first, "$HCHDG,60.00,", 13) == 0);
    assert_int_equal(count_lines(tx, "HCHDG"), 2); /* 0.5 s at 5 Hz, the grid restarted */
}

static void test_rate_scheduling(void **state)
{
    (void)state;
    expect_reply("$PMCL,SET,OUTPUT,HDG", "PMCL,ACK,SET,OUTPUT,HDG");
    assert_int_equal(outputs_in_second(10, 50.0), 10);
    assert_int_equal(outputs_in_second(1, 50.0), 1);
    assert_int_equal(outputs_in_second(5, 50.0), 5);
    assert_int_equal(outputs_in_second(25, 50.0), 25);
    assert_int_equal(outputs_in_second(50, 50.0), 50);
    assert_int_equal(outputs_in_second(10, 100.0), 10);
    assert_int_equal(outputs_in_second(10, 33.0), 10);

    /* After a 5 s gap in the samples: one output, not a burst of 50 to catch up. */
    expect_reply("$PMCL,SET,RATE,10", "PMCL,ACK,SET,RATE,10");
    feed_level(50, 50.0, 10.0);
    t_next_us += 5000000u;
    const char *out = feed_level(1, 50.0, 10.0);
    assert_true(count_lines(out, "HCHDG") <= 1);
    out = feed_level(50, 50.0, 10.0);
    assert_true(count_lines(out, "HCHDG") >= 9 && count_lines(out, "HCHDG") <= 11);
}

/* Invalid sensor data: no usable reading, so every value empty with the alarm 'P' (ICD §4 as
 * revised in issue 11), never NaN on the wire. */
static void test_invalid_samples(void **state)
{
    (void)state;
    fake_board_tx_clear(&board);
    for (int i = 0; i < 30; i++) {
        struct hal_sample s = fake_sample(t_next_us, NAN, 1e30, INFINITY, 0, 0, 0);
        t_next_us += 20000u;
        fake_board_push_sample(&board, &s);
        app_poll(&app);
    }
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    int n = check_all(lines);
    assert_true(n >= 4);
    assert_null(strstr(board.tx, "nan"));
    assert_null(strstr(board.tx, "inf"));
    assert_non_null(strstr(board.tx, "$HCHDG,,,,,*"));
    assert_non_null(strstr(board.tx, "$PTNTHPR,,P,,P,,P*"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_boot_banner_blank, setup),
        cmocka_unit_test_setup(test_checksum, setup),
        cmocka_unit_test_setup(test_unknown_words, setup),
        cmocka_unit_test_setup(test_bad_numbers, setup),
        cmocka_unit_test_setup(test_line_errors, setup),
        cmocka_unit_test_setup(test_rate_bandwidth, setup),
        cmocka_unit_test_setup(test_output_list, setup),
        cmocka_unit_test_setup(test_decl, setup),
        cmocka_unit_test_setup(test_mount, setup),
        cmocka_unit_test_setup(test_get, setup),
        cmocka_unit_test_setup(test_info, setup),
        cmocka_unit_test_setup(test_info_counters, setup),
        cmocka_unit_test_setup(test_info_with_calibration, setup),
        cmocka_unit_test_setup(test_save_power_cycle, setup),
        cmocka_unit_test_setup(test_corrupt_config_boots_defaults, setup),
        cmocka_unit_test_setup(test_circular_average, setup),
        cmocka_unit_test_setup(test_rate_scheduling, setup),
        cmocka_unit_test_setup(test_rate_change_starts_clean_interval, setup),
        cmocka_unit_test_setup(test_invalid_samples, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
