/*
 * PTNTHPR status letters through the real main loop (ICD §4): N normal, M magnetic
 * disturbance against the calibrated field and dip (SET,DISTURB limits), O over-range
 * (saturation, near vertical: heading field empty), C while a calibration collects.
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
    fake_board_rx(&board, line);
    fake_board_rx(&board, "\r\n");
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

static void test_normal_and_disturbed(void **state)
{
    (void)state;
    expect_status(hold(50.0, 60.0, 0.0, 0), 'N', 'N', 'N');
    expect_status(hold(51.5, 60.0, 0.0, 0), 'N', 'N', 'N');   /* +3 %: inside 5 % */
    expect_status(hold(54.0, 60.0, 0.0, 0), 'M', 'N', 'N');   /* +8 % */
    expect_status(hold(45.0, 60.0, 0.0, 0), 'M', 'N', 'N');   /* −10 % */
    expect_status(hold(50.0, 62.0, 0.0, 0), 'N', 'N', 'N');   /* dip +2°: inside 3° */
    expect_status(hold(50.0, 65.0, 0.0, 0), 'M', 'N', 'N');   /* dip +5° */
    expect_status(hold(50.0, 60.0, 40.0, 0), 'N', 'N', 'N');  /* tilted, same field: fine */
    send("$PMCL,SET,DISTURB,10,6");
    expect_status(hold(54.0, 60.0, 0.0, 0), 'N', 'N', 'N');
    expect_status(hold(50.0, 65.0, 0.0, 0), 'N', 'N', 'N');
    expect_status(hold(56.0, 60.0, 0.0, 0), 'M', 'N', 'N');
}

static void test_over_range(void **state)
{
    (void)state;
    expect_status(hold(50.0, 60.0, 0.0, HAL_SAMPLE_MAG_SATURATED), 'O', 'O', 'O');
    /* Straight up: pitch is fine, roll and heading are not; the heading field is empty. */
    const char *s = hold(50.0, 60.0, 90.0, 0);
    expect_status(s, 'O', 'N', 'O');
    assert_true(strncmp(s, "$PTNTHPR,,O,90.00,", 18) == 0);
    expect_status(hold(50.0, 60.0, 0.0, 0), 'N', 'N', 'N');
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
        cmocka_unit_test_setup(test_normal_and_disturbed, setup_calibrated),
        cmocka_unit_test_setup(test_over_range, setup_calibrated),
        cmocka_unit_test_setup(test_calibrating, setup_calibrated),
        cmocka_unit_test_setup(test_no_reference_no_disturbance, setup_uncalibrated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
