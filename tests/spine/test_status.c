/*
 * PTNTHPR status letters through the real main loop (ICD §4 as revised in issue 11): the
 * HMR3000 letters N, M/L (low warning/alarm), O/P (high warning/alarm), C while a
 * calibration collects; an alarm leaves its value's field empty.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fake_board.h"
#include "firmware/app.h"

static struct fake_board board;
static struct app app;
static uint64_t t_us;

#define DEG 0.017453292519943295

static void power_on(void)
{
    board.now_us = 0;
    board.sample_count = 0;
    board.rx_count = 0;
    app_init(&app, &board.hal);
    t_us = 1000000u;
}

/* A calibrated device: identity correction, reference field 50 µT, dip 60°. */
static int setup_calibrated(void **state)
{
    (void)state;
    fake_board_init(&board);
    struct onsite_record rec;
    onsite_record_none(&rec);
    rec.mode = ONSITE_SPACE_POINTS;
    rec.points = 12;
    rec.field_ut = 50.0f;
    rec.dip_deg = 60.0f;
    assert_int_equal(param_store_save(&board.hal, PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, ONSITE_RECORD_VERSION,
                                      &rec, sizeof rec), HAL_OK);
    power_on();
    return 0;
}

static int setup_uncalibrated(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    return 0;
}

static void send(const char *line)
{
    fake_board_rx_line(&board, line);
    app_poll(&app);
}

/* 0.5 s of a level board facing north in a field of f µT at the given dip; returns the
 * last PTNTHPR sentence. flags: extra hal_sample flags. */
static const char *hold(double f, double dip_deg, double pitch_deg, uint32_t flags)
{
    fake_board_tx_clear(&board);
    double bx = f * cos(dip_deg * DEG), bz = f * sin(dip_deg * DEG);
    double cp = cos(pitch_deg * DEG), sp = sin(pitch_deg * DEG);
    for (int i = 0; i < 25; i++) {
        /* Nose up by pitch: body = Ry(pitch)ᵀ·NED. */
        struct hal_sample s = fake_sample(t_us, cp * bx - sp * bz, 0.0, sp * bx + cp * bz, -sp, 0.0, cp);
        s.flags |= flags;
        fake_board_push_sample(&board, &s);
        t_us += 20000u;
        app_poll(&app);
    }
    static char last[100];
    const char *p = board.tx, *found = NULL;
    while ((p = strstr(p, "$PTNTHPR,")) != NULL) {
        found = p;
        p++;
    }
    assert_non_null(found);
    const char *end = strstr(found, "\r\n");
    snprintf(last, sizeof last, "%.*s", (int)(end - found), found);
    return last;
}

/* The status letters (fields 2, 4, 6) of a PTNTHPR sentence. */
static void expect_status(const char *s, char hs, char ps, char rs)
{
    char h[16], st[3];
    int k = 0;
    const char *p = s;
    for (int field = 0; field <= 6 && p; field++) {
        const char *comma = strchr(p, ',');
        if (field == 1) {
            snprintf(h, sizeof h, "%.*s", comma ? (int)(comma - p) : 0, p);
        }
        if (field == 2 || field == 4 || field == 6) {
            st[k++] = *p;
        }
        p = comma ? comma + 1 : NULL;
    }
    if (st[0] != hs || st[1] != ps || st[2] != rs) {
        print_error("%s: want %c %c %c\n", s, hs, ps, rs);
    }
    assert_int_equal(st[0], hs);
    assert_int_equal(st[1], ps);
    assert_int_equal(st[2], rs);
}

/* The heading field of a PTNTHPR sentence is empty. */
static int heading_empty(const char *s) { return strncmp(s, "$PTNTHPR,,", 10) == 0; }

/* ICD §4 as revised (issue 11): below the expected field by more than the SET,DISTURB
 * limit M, by more than twice L (alarm: empty heading); above O / P. Reference here: the
 * calibration's 50 µT, dip 60°; limits 5 % and 3°. */
static void test_field_letters(void **state)
{
    (void)state;
    expect_status(hold(50.0, 60.0, 0.0, 0), 'N', 'N', 'N');
    expect_status(hold(51.5, 60.0, 0.0, 0), 'N', 'N', 'N');   /* +3 %: inside 5 % */
    expect_status(hold(54.0, 60.0, 0.0, 0), 'O', 'N', 'N');   /* +8 %: high warning */
    assert_false(heading_empty(hold(54.0, 60.0, 0.0, 0)));     /* a warning keeps the value */
    expect_status(hold(47.0, 60.0, 0.0, 0), 'M', 'N', 'N');   /* −6 %: low warning */
    expect_status(hold(40.0, 60.0, 0.0, 0), 'L', 'N', 'N');   /* −20 %: low alarm */
    assert_true(heading_empty(hold(40.0, 60.0, 0.0, 0)));      /* an alarm empties it */
    expect_status(hold(60.0, 60.0, 0.0, 0), 'P', 'N', 'N');   /* +20 %: high alarm */
    assert_true(heading_empty(hold(60.0, 60.0, 0.0, 0)));
    expect_status(hold(50.0, 62.0, 0.0, 0), 'N', 'N', 'N');   /* dip +2°: inside 3° */
    expect_status(hold(50.0, 65.0, 0.0, 0), 'O', 'N', 'N');   /* dip +5° */
    expect_status(hold(50.0, 55.0, 0.0, 0), 'M', 'N', 'N');   /* dip −5° */
    expect_status(hold(50.0, 67.0, 0.0, 0), 'P', 'N', 'N');   /* dip +7° > 2·3° */
    expect_status(hold(50.0, 60.0, 40.0, 0), 'N', 'N', 'N');  /* tilted, same field: fine */
    send("$PMCL,SET,DISTURB,10,6");
    expect_status(hold(54.0, 60.0, 0.0, 0), 'N', 'N', 'N');
    expect_status(hold(50.0, 65.0, 0.0, 0), 'N', 'N', 'N');
    expect_status(hold(56.0, 60.0, 0.0, 0), 'O', 'N', 'N');
}

/* Tilt: beyond the warning O (value kept), beyond the alarm or vertical P (empty); a driver
 * that flags the magnetometer saturated: no usable reading, P and empty heading. */
static void test_tilt_and_saturation(void **state)
{
    (void)state;
    expect_status(hold(50.0, 60.0, 0.0, HAL_SAMPLE_MAG_SATURATED), 'P', 'N', 'N');
    assert_true(heading_empty(hold(50.0, 60.0, 0.0, HAL_SAMPLE_MAG_SATURATED)));
    expect_status(hold(50.0, 60.0, 70.0, 0), 'N', 'O', 'N');  /* 70° > 65° warning */
    const char *s = hold(50.0, 60.0, 90.0, 0);                /* straight up */
    expect_status(s, 'P', 'P', 'P');
    assert_true(strncmp(s, "$PTNTHPR,,P,,P,,P", 17) == 0);
    send("$PMCL,SET,TILT,30,50,0.25");
    expect_status(hold(50.0, 60.0, 40.0, 0), 'N', 'O', 'N');
    s = hold(50.0, 60.0, 55.0, 0);
    expect_status(s, 'N', 'P', 'N');
    assert_non_null(strstr(s, ",,P,"));                        /* pitch empty */
    expect_status(hold(50.0, 60.0, 0.0, 0), 'N', 'N', 'N');
}

/* No usable accelerometer: pitch and roll P with empty fields (and no heading either). */
static void test_no_accelerometer(void **state)
{
    (void)state;
    fake_board_tx_clear(&board);
    for (int i = 0; i < 25; i++) {
        struct hal_sample smp = fake_sample(t_us, 25.0, 0.0, 43.3, 0.0, 0.0, 1.0);
        smp.flags &= ~(uint32_t)HAL_SAMPLE_ACC_OK;
        fake_board_push_sample(&board, &smp);
        t_us += 20000u;
        app_poll(&app);
    }
    assert_non_null(strstr(board.tx, "$PTNTHPR,,P,,P,,P*"));
}

/* The expected field is WMM's once a position is set: at 80° N 0° E on 2025-01-01 NOAA's
 * test table gives F = 55178.5 nT, I = 83.21°. */
static void test_expected_field_from_wmm(void **state)
{
    (void)state;
    send("$PMCL,SET,DECL,AUTO,80,0,0,2025-01-01");
    expect_status(hold(55.18, 83.21, 0.0, 0), 'N', 'N', 'N');
    expect_status(hold(52.0, 83.21, 0.0, 0), 'M', 'N', 'N');  /* −5.8 % */
    expect_status(hold(55.18, 89.0, 0.0, 0), 'O', 'N', 'N');  /* dip +5.8° */
    expect_status(hold(50.0, 60.0, 0.0, 0), 'L', 'N', 'N');   /* the calibration's field: far off */
}

static void test_calibrating(void **state)
{
    (void)state;
    send("$PMCL,CAL,START,SPACE_ROTATION");
    expect_status(hold(50.0, 60.0, 0.0, 0), 'C', 'N', 'N');
    send("$PMCL,CAL,ABORT");
    expect_status(hold(50.0, 60.0, 0.0, 0), 'N', 'N', 'N');
}

/* Without an on-site calibration there is no reference: no M, whatever the field. */
static void test_no_reference_no_disturbance(void **state)
{
    (void)state;
    expect_status(hold(65.0, 75.0, 0.0, 0), 'N', 'N', 'N');
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_field_letters, setup_calibrated),
        cmocka_unit_test_setup(test_tilt_and_saturation, setup_calibrated),
        cmocka_unit_test_setup(test_no_accelerometer, setup_calibrated),
        cmocka_unit_test_setup(test_expected_field_from_wmm, setup_calibrated),
        cmocka_unit_test_setup(test_calibrating, setup_calibrated),
        cmocka_unit_test_setup(test_no_reference_no_disturbance, setup_uncalibrated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
