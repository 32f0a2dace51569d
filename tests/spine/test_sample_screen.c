/*
 * Sample screening, lost-sensor output and $PMCL,STATUS through the real main loop (issue
 * 11, ICD §4): an implausible sample is left out of the averages and counted; a frozen
 * magnetometer (with a live accelerometer) and a pegged one give 'P' with empty headings;
 * without samples the output goes on at its rate with 'P'; STATUS reports the counters in
 * sentences of at most 82 characters.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fake_board.h"
#include "firmware/app.h"
#include "nmea_check.h"

#define DEG 0.017453292519943295

static struct fake_board board;
static struct app app;
static uint64_t t_us;
static uint32_t noise_state = 1u;

static double noise(double amp)
{
    noise_state = noise_state * 1664525u + 1013904223u;
    return amp * ((double)(noise_state >> 8) / 8388608.0 - 1.0);
}

static int setup(void **state)
{
    (void)state;
    fake_board_init(&board);
    app_init(&app, &board.hal);
    fake_board_tx_clear(&board);
    t_us = 1000000u;
    return 0;
}

/* A level board at heading h (deg) in 20 µT horizontal / 40 µT down, with sensor noise. */
static struct hal_sample level(double h_deg)
{
    double c = cos(h_deg * DEG), s = sin(h_deg * DEG);
    struct hal_sample smp = fake_sample(t_us, 20.0 * c + noise(0.05), -20.0 * s + noise(0.05), 40.0 + noise(0.05),
                                        noise(0.001), noise(0.001), 1.0 + noise(0.001));
    t_us += 20000u;
    return smp;
}

static void push(const struct hal_sample *s)
{
    assert_true(fake_board_push_sample(&board, s));
    app_poll(&app);
}

static const char *cmd(const char *line)
{
    fake_board_tx_clear(&board);
    fake_board_rx_line(&board, line);
    app_poll(&app);
    return board.tx;
}

/* Every line valid; returns the number of lines starting with prefix. */
static int count(const char *prefix)
{
    static struct nmea_line lines[NMEA_CHECK_MAX_LINES];
    int n = nmea_split_stream(board.tx, board.tx_len, lines, NMEA_CHECK_MAX_LINES), k = 0;
    for (int i = 0; i < n; i++) {
        assert_null(nmea_check_sentence(lines[i].s, lines[i].len));
        k += strncmp(lines[i].s, prefix, strlen(prefix)) == 0;
    }
    return k;
}

/* Field `index` (0 = address) of the STATUS sentence whose field 1 is `kind`. */
static unsigned long status_field(const char *kind, int index)
{
    const char *r = cmd("$PMCL,STATUS");
    char key[40];
    snprintf(key, sizeof key, "$PMCL,STATUS,%s,", kind);
    const char *p = strstr(r, key);
    assert_non_null(p);
    for (int i = 0; i < index + 2; i++) { /* past "$PMCL," "STATUS," "<kind>," ... */
        p = strchr(p, ',') + 1;
    }
    return strtoul(p, NULL, 10);
}

static void test_spike_left_out(void **state)
{
    (void)state;
    for (int i = 0; i < 50; i++) {
        struct hal_sample s = level(30.0);
        push(&s);
    }
    fake_board_tx_clear(&board);
    for (int i = 0; i < 50; i++) {
        struct hal_sample s = level(30.0);
        if (i == 20) { /* 8 g and 3 µT */
            s.mag_ut[0] = 3.0f, s.mag_ut[1] = 0.0f, s.mag_ut[2] = 0.0f;
            s.acc_g[0] = 5.657f, s.acc_g[1] = 0.0f, s.acc_g[2] = 5.657f;
        }
        push(&s);
    }
    /* Every heading within 0.2° of 30 and every letter N: the spike never got in. */
    const char *p = board.tx;
    int n = 0;
    while ((p = strstr(p, "$PTNTHPR,")) != NULL) {
        double h = strtod(p + 9, NULL);
        assert_true(fabs(h - 30.0) < 0.2);
        assert_true(strncmp(strchr(p + 9, ','), ",N,", 3) == 0);
        p++, n++;
    }
    assert_true(n >= 9);
    assert_int_equal(status_field("SAMPLES", 1), 100);
    assert_int_equal(status_field("SAMPLES", 2), 1); /* rejected: field out of range */
}

static void test_frozen_and_pegged(void **state)
{
    (void)state;
    for (int i = 0; i < 25; i++) {
        struct hal_sample s = level(10.0);
        push(&s);
    }
    /* The board turns; the magnetometer repeats its last reading for 1 s. */
    struct hal_sample stuck = level(10.0);
    fake_board_tx_clear(&board);
    for (int i = 0; i < 50; i++) {
        struct hal_sample s = level(10.0 + i * 0.24);
        memcpy(s.mag_ut, stuck.mag_ut, sizeof s.mag_ut);
        push(&s);
    }
    /* Detected after at most 0.2 s + one output: the last 7 outputs are P and empty. */
    const char *p = board.tx, *hpr[16];
    int n = 0;
    while ((p = strstr(p, "$PTNTHPR,")) != NULL && n < 16) {
        hpr[n++] = p++;
    }
    assert_true(n >= 9);
    for (int i = n - 7; i < n; i++) {
        assert_true(strncmp(hpr[i], "$PTNTHPR,,P,", 12) == 0);
    }
    unsigned long frozen = status_field("SAMPLES", 4);
    assert_true(frozen >= 38 && frozen <= 45);
    /* Pegged at ±800 µT (no driver flag): judged from the values. */
    fake_board_tx_clear(&board);
    for (int i = 0; i < 25; i++) {
        struct hal_sample s = level(10.0);
        s.mag_ut[0] = 800.0f, s.mag_ut[1] = -800.0f, s.mag_ut[2] = 800.0f;
        push(&s);
    }
    assert_true(count("$PTNTHPR,") >= 4);
    assert_int_equal(count("$PTNTHPR,,P,"), count("$PTNTHPR,")); /* no heading claimed */
    /* Every one of the 25 rejected: out of range, and once it repeats long enough, frozen
     * (each reading is counted once, by its first cause). */
    unsigned long range = status_field("SAMPLES", 2), frozen2 = status_field("SAMPLES", 4);
    assert_true(range >= 10);
    assert_int_equal(range + (frozen2 - frozen), 25);
    /* A moving magnetometer again: back to N. */
    fake_board_tx_clear(&board);
    for (int i = 0; i < 25; i++) {
        struct hal_sample s = level(10.0);
        push(&s);
    }
    assert_non_null(strstr(board.tx, ",N,0.")); /* heading letter N with a pitch value */
}

static void test_lost_sensor_keeps_output(void **state)
{
    (void)state;
    for (int i = 0; i < 50; i++) {
        struct hal_sample s = level(45.0);
        push(&s);
    }
    fake_board_tx_clear(&board);
    /* 2 s without samples: the main loop keeps polling on the board's clock. */
    for (int i = 0; i < 200; i++) {
        board.now_us += 10000u;
        app_poll(&app);
    }
    int n = count("$PTNTHPR,,P,,P,,P*");
    assert_true(n >= 16 && n <= 18); /* 10 Hz from 0.3 s on */
    assert_int_equal(count("$HCHDG,,"), n);
    assert_int_equal(status_field("ERRORS", 2), 1); /* one loss */
    /* Samples again: normal output. */
    t_us = board.now_us + 20000u;
    fake_board_tx_clear(&board);
    for (int i = 0; i < 25; i++) {
        struct hal_sample s = level(45.0);
        push(&s);
    }
    assert_non_null(strstr(board.tx, "$PTNTHPR,45."));
}

static int cause_watchdog(void *ctx)
{
    (void)ctx;
    return HAL_RESET_WATCHDOG;
}

static void test_status_sentences(void **state)
{
    (void)state;
    cmd("$PMCL,GET,RATE*00");             /* a checksum error */
    cmd("$PMCL,SET,RATE,5\x01");          /* bad bytes */
    assert_int_equal(status_field("ERRORS", 3), 2);
    assert_int_equal(status_field("ERRORS", 4), 0);
    assert_non_null(strstr(cmd("$PMCL,STATUS"), "$PMCL,STATUS,RESET,UNKNOWN,UPTIME,"));
    assert_non_null(strstr(cmd("$PMCL,STATUS,X"), "$PMCL,ERR,3,"));
    /* Reset cause from the optional HAL op. */
    board.hal.reset_cause = cause_watchdog;
    app_init(&app, &board.hal);
    board.now_us = 3600u * 1000000u + 5u;
    assert_non_null(strstr(cmd("$PMCL,STATUS"), "$PMCL,STATUS,RESET,WATCHDOG,UPTIME,3600*"));
    /* Every counter at its maximum: still three sentences within 82 characters. */
    memset(&app.counters, 0xFF, sizeof app.counters);
    cmd("$PMCL,STATUS");
    assert_int_equal(count("$PMCL,STATUS,"), 3);
    assert_int_equal(count("$PMCL,ERR"), 0);
    /* SET,TILT / GET,TILT, refused out of range, saved with the configuration. */
    assert_non_null(strstr(cmd("$PMCL,SET,TILT,30,50,0.2"), "$PMCL,ACK,SET,TILT,30,50,0.2*"));
    assert_non_null(strstr(cmd("$PMCL,SET,TILT,50,30,0.2"), "$PMCL,ERR,3,"));
    assert_non_null(strstr(cmd("$PMCL,SET,TILT,30,50,5"), "$PMCL,ERR,3,"));
    assert_non_null(strstr(cmd("$PMCL,SAVE"), "$PMCL,ACK,SAVE"));
    app_init(&app, &board.hal);
    assert_non_null(strstr(cmd("$PMCL,GET,TILT"), "$PMCL,ACK,GET,TILT,30.0,50.0,0.20*"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_spike_left_out, setup),
        cmocka_unit_test_setup(test_frozen_and_pegged, setup),
        cmocka_unit_test_setup(test_lost_sensor_keeps_output, setup),
        cmocka_unit_test_setup(test_status_sentences, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
