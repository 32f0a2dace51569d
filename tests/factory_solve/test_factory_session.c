/*
 * The factory session through the real main loop (fake board): a whole procedure solved on
 * the device and stored only by SAVE; a locked device refusing every FACTORY write; the
 * state and argument errors; a version-1 factory record migrating on upgrade (parameters
 * and unlock code kept); and the factory area intact after 1000 configuration and on-site
 * saves cut by power failures, and after a FACTORY,SAVE cut at every flash operation.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <math.h>

#include "factory_case.h"
#include "fake_board.h"
#include "firmware/app.h"
#include "firmware/factory_record_load.h"
#include "firmware/onsite_record.h"
#include "firmware/param_store.h"

static struct fake_board board;
static struct app app;
static uint64_t clock_us;   /* the samples' clock: the board's clock follows them */

static void power_on(void)
{
    board.sample_count = 0;
    board.rx_count = 0;
    fake_flash_power_on(&board.flash);
    clock_us = board.now_us;
    app_init(&app, &board.hal);
    fake_board_tx_clear(&board);
}

static const char *cmd(const char *line)
{
    fake_board_tx_clear(&board);
    fake_board_rx_line(&board, line);
    app_poll(&app);
    while (app_solve_busy(&app)) {
        app_poll(&app);   /* FACTORY,END: the solve job's steps, then its RESULT */
    }
    return board.tx;
}

static void expect(const char *line, const char *prefix)
{
    const char *r = cmd(line);
    if (strncmp(r, prefix, strlen(prefix)) != 0) {
        print_error("%s -> %s (want %s...)\n", line, r, prefix);
    }
    assert_true(strncmp(r, prefix, strlen(prefix)) == 0);
}

/* 1.2 s of a static position at 50 Hz through the main loop; returns what was sent. */
static const char *hold(const struct factory_position *p)
{
    fake_board_tx_clear(&board);
    for (int i = 0; i < 60; i++) {
        clock_us += 20000;
        struct hal_sample s = fake_sample(clock_us, p->mag_raw_ut.x, p->mag_raw_ut.y, p->mag_raw_ut.z,
                                          p->acc_raw_g.x, p->acc_raw_g.y, p->acc_raw_g.z);
        s.temp_c = p->temp_c;
        fake_board_push_sample(&board, &s);
        if (board.sample_count >= 16) {
            app_poll(&app);
        }
    }
    while (board.sample_count > 0) {
        app_poll(&app);
    }
    return board.tx;
}

static void point(const struct factory_position *p, int with_ref)
{
    char line[96];
    if (with_ref) {
        snprintf(line, sizeof line, "$PMCL,FACTORY,POINT,%.3f,%.3f,%.3f", (double)p->ref_pitch_deg,
                 (double)p->ref_roll_deg, (double)p->ref_heading_deg);
    } else {
        snprintf(line, sizeof line, "$PMCL,FACTORY,POINT");
    }
    expect(line, "$PMCL,ACK,FACTORY,POINT,CAPTURING*");
    assert_non_null(strstr(hold(p), "$PMCL,FACTORY,POINT,"));
}

static int make_positions(struct factory_position *pos, struct fc_truth *t)
{
    struct fc_rng rng;
    fc_seed(&rng, 42);
    fc_random_truth(&rng, t);
    t->mag_noise_ut = 0.0;
    t->acc_noise_g = 0.0;
    return fc_make_set(t, &rng, 25.0, 0, 0.0, 1, pos);
}

static void test_procedure_solved_and_saved(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    struct factory_position pos[FACTORY_MAX_POSITIONS];
    struct fc_truth t;
    int n = make_positions(pos, &t);
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,FACTORY,UNLOCK*");
    expect("$PMCL,FACTORY,START,BOTH,50", "$PMCL,ACK,FACTORY,START,BOTH,50*");
    expect("$PMCL,FACTORY,START,BOTH", "$PMCL,ERR,6,SESSION_ACTIVE");
    expect("$PMCL,FACTORY,SAVE", "$PMCL,ERR,6,SESSION_ACTIVE");
    for (int i = 0; i < n; i++) {
        point(&pos[i], 1);
    }
    const char *r = cmd("$PMCL,FACTORY,END");
    assert_non_null(strstr(r, "$PMCL,FACTORY,RESULT,OK,BOTH,24,6,9*"));
    assert_non_null(strstr(r, "$PMCL,FACTORY,TEMP_MAG,"));
    /* every sentence of the result within 82 characters */
    for (const char *l = r; (l = strchr(l, '$')) != NULL; l++) {
        const char *e = strchr(l, '\n');
        assert_non_null(e);
        assert_true(e - l + 1 <= 82);
    }
    /* until SAVE the parameters in use are the old (nominal) ones */
    expect("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,FACTORY,GET,MAG_GAIN,1.000000,1.000000,1.000000*");
    expect("$PMCL,FACTORY,SAVE", "$PMCL,ACK,FACTORY,SAVE*");
    power_on();
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,");
    const char *prefix = "$PMCL,ACK,FACTORY,GET,MAG_GAIN,";
    r = cmd("$PMCL,FACTORY,GET,MAG_GAIN");
    assert_true(strncmp(r, prefix, strlen(prefix)) == 0);
    assert_true(fabs(atof(r + strlen(prefix)) - t.mag.gain[0]) < 5e-4); /* the solved gain is in use */
    char want[96];
    snprintf(want, sizeof want, "%.40s", r);
    struct factory_record rec;
    assert_int_equal(factory_record_load(&board.hal, &rec), PARAM_LOADED);
    assert_true(fc_rotation_diff_deg((float[3]){rec.ext.acc_align_rad.x, rec.ext.acc_align_rad.y,
                                                rec.ext.acc_align_rad.z},
                                     t.acc_align_deg) < 0.02);

    /* A FAIL result cannot be saved, and the stored result stays. */
    expect("$PMCL,FACTORY,START,ACCEL", "$PMCL,ACK,");
    for (int i = 0; i < 11; i++) {
        point(&pos[i], 0);
    }
    r = cmd("$PMCL,FACTORY,END");
    assert_non_null(strstr(r, "$PMCL,FACTORY,RESULT,FAIL,TOO_FEW_POSITIONS,11,"));
    expect("$PMCL,FACTORY,SAVE", "$PMCL,ERR,10,NO_OK_RESULT_TO_SAVE");
    expect("$PMCL,FACTORY,ABORT", "$PMCL,ACK,FACTORY,ABORT*");
    r = cmd("$PMCL,FACTORY,GET,MAG_GAIN");
    assert_true(strncmp(r, want, strlen(want)) == 0);
}

static void test_errors(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,POINT", "$PMCL,ERR,6,NO_FACTORY_SESSION");
    expect("$PMCL,FACTORY,END", "$PMCL,ERR,6,NO_FACTORY_SESSION");
    expect("$PMCL,FACTORY,START", "$PMCL,ERR,3,");
    expect("$PMCL,FACTORY,START,GYRO", "$PMCL,ERR,3,");
    expect("$PMCL,FACTORY,START,MAG,5", "$PMCL,ERR,3,");
    expect("$PMCL,FACTORY,START,MAG,50,1", "$PMCL,ERR,3,");
    expect("$PMCL,FACTORY,START,MAG", "$PMCL,ACK,FACTORY,START,MAG*");
    expect("$PMCL,FACTORY,POINT,1,2", "$PMCL,ERR,3,");
    expect("$PMCL,FACTORY,POINT,95,0,0", "$PMCL,ERR,3,PITCH_90_ROLL_180_HEADING_0_360");
    expect("$PMCL,FACTORY,POINT,0,0,360", "$PMCL,ERR,3,");
    expect("$PMCL,FACTORY,POINT,0,0,x", "$PMCL,ERR,3,");
    expect("$PMCL,FACTORY,POINT", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,POINT", "$PMCL,ERR,6,CAPTURE_IN_PROGRESS");
    /* a capture with shaking readings is refused MOVED */
    struct factory_position p;
    memset(&p, 0, sizeof p);
    fake_board_tx_clear(&board);
    for (int i = 0; i < 60; i++) {
        clock_us += 20000;
        /* (a live magnetometer: bit-identical readings would be screened out as frozen) */
        struct hal_sample s = fake_sample(clock_us, 20 + 0.01 * (i % 3), 0, 40, (i % 2) ? 0.05 : -0.05, 0, 1);
        fake_board_push_sample(&board, &s);
        app_poll(&app);
    }
    assert_non_null(strstr(board.tx, "$PMCL,ERR,10,MOVED"));
    (void)p;
}

/* Locked: every FACTORY command but UNLOCK is refused, and nothing is written. */
static void test_locked_refuses_every_write(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    static const char *const words[] = {
        "$PMCL,FACTORY,START,BOTH", "$PMCL,FACTORY,START,MAG,50", "$PMCL,FACTORY,POINT", "$PMCL,FACTORY,POINT,0,0,0",
        "$PMCL,FACTORY,END",        "$PMCL,FACTORY,ABORT",        "$PMCL,FACTORY,SAVE",  "$PMCL,FACTORY,RESET",
        "$PMCL,FACTORY,SET,MAG_GAIN,1.1,1,1", "$PMCL,FACTORY,CODE,NEWCODE", "$PMCL,FACTORY,GET,MAG_GAIN",
        "$PMCL,FACTORY,LOCK"};
    fake_flash_count_reset(&board.flash);
    for (unsigned i = 0; i < sizeof words / sizeof words[0]; i++) {
        expect(words[i], "$PMCL,ERR,9,");
    }
    assert_int_equal(board.flash.progs + board.flash.erases, 0);
    assert_true(app.factory_cal.state == FACTORY_SESSION_IDLE);
    /* after LOCK the same */
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,START,BOTH", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,LOCK", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,END", "$PMCL,ERR,9,");
    expect("$PMCL,FACTORY,SAVE", "$PMCL,ERR,9,");
}

/* A version-1 record (before issue 9) loads: the parameters and the unlock code survive. */
static void test_version1_record_migrates(void **state)
{
    (void)state;
    fake_board_init(&board);
    struct factory_record_v1 v1;
    memset(&v1, 0, sizeof v1);
    factory_params_nominal(&v1.params);
    v1.params.mag.gain = vec3f(1.05f, 0.97f, 1.01f);
    v1.params.acc.offset = vec3f(0.01f, -0.02f, 0.005f);
    memcpy(v1.unlock_code, "OLDCODE", 8);
    assert_int_equal(param_store_save(&board.hal, PARAM_AREA_FACTORY, FACTORY_RECORD_KIND, FACTORY_RECORD_VERSION_1,
                                      &v1, sizeof v1),
                     HAL_OK);
    board.sample_count = 0;
    app_init(&app, &board.hal);
    assert_non_null(strstr(board.tx, ",FAC,OK*"));
    fake_board_tx_clear(&board);
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ERR,9,");
    expect("$PMCL,FACTORY,UNLOCK,OLDCODE", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,FACTORY,GET,MAG_GAIN,1.050000,0.970000,1.010000*");
    assert_true(app.factory.ext.acc_align_rad.x == 0.0f && app.factory.ext.mag.offset_per_c.y == 0.0f);
    /* changing the code on a migrated device keeps its parameters (stored as version 2) */
    expect("$PMCL,FACTORY,CODE,NEWCODE", "$PMCL,ACK,FACTORY,CODE*");
    power_on();
    expect("$PMCL,FACTORY,UNLOCK,NEWCODE", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,FACTORY,GET,MAG_GAIN,1.050000,0.970000,1.010000*");
    expect("$PMCL,FACTORY,GET,ACC_OFFSET", "$PMCL,ACK,FACTORY,GET,ACC_OFFSET,0.010000,-0.020000,0.005000*");
    /* an implausible extension in flash is refused (external input) */
    struct factory_record bad;
    assert_int_equal(factory_record_load(&board.hal, &bad), PARAM_LOADED);
    bad.ext.acc.offset_per_c.x = 1.0f; /* 1 g/°C */
    assert_int_equal(param_store_save(&board.hal, PARAM_AREA_FACTORY, FACTORY_RECORD_KIND, FACTORY_RECORD_VERSION,
                                      &bad, sizeof bad),
                     HAL_OK);
    assert_int_equal(factory_record_load(&board.hal, &bad), PARAM_CORRUPT);
}

static unsigned long long lcg = 12345;
static uint32_t rnd(uint32_t n)
{
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return (uint32_t)((lcg >> 33) % n);
}

/* The factory area is never touched by configuration or on-site saves, power cuts included;
 * a FACTORY,SAVE cut anywhere leaves the old or the new record, never neither. */
static void test_factory_area_survives_power_cuts(void **state)
{
    (void)state;
    fake_board_init(&board);
    power_on();
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,SET,MAG_GAIN,1.04,0.96,1.02", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,SAVE", "$PMCL,ACK,");
    struct factory_record want, got;
    assert_int_equal(factory_record_load(&board.hal, &want), PARAM_LOADED);
    int cuts = 0;
    for (int i = 0; i < 1000; i++) {
        fake_flash_count_reset(&board.flash);
        if (rnd(4) != 0) {
            fake_flash_cut_at(&board.flash, rnd(8), rnd(16), (uint8_t)(rnd(2) ? 0xF0 : 0x00));
            cuts++;
        }
        if (rnd(2)) {
            char line[40];
            snprintf(line, sizeof line, "$PMCL,SET,RATE,%u", 1u + rnd(20));
            cmd(line);
            cmd("$PMCL,SAVE");
        } else {
            /* an on-site record, stored the way CAL,SAVE stores it */
            struct onsite_record o;
            onsite_record_none(&o);
            o.field_ut = 20.0f + (float)rnd(40);
            (void)param_store_save(&board.hal, PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, ONSITE_RECORD_VERSION, &o,
                                   sizeof o);
        }
        power_on();
        assert_int_equal(factory_record_load(&board.hal, &got), PARAM_LOADED);
        assert_memory_equal(&got, &want, sizeof want);
        assert_int_equal(app.factory_status, PARAM_LOADED);
    }
    assert_true(cuts > 600);

    /* FACTORY,SAVE of a solved result cut at each of its flash operations */
    struct factory_position pos[FACTORY_MAX_POSITIONS];
    struct fc_truth t;
    int n = make_positions(pos, &t);
    for (uint32_t cut = 0; cut < 12; cut++) {
        power_on();
        expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,");
        expect("$PMCL,FACTORY,START,BOTH,50", "$PMCL,ACK,");
        for (int i = 0; i < n; i++) {
            point(&pos[i], 1);
        }
        assert_non_null(strstr(cmd("$PMCL,FACTORY,END"), ",RESULT,OK,"));
        struct factory_record solved = app.factory;
        solved.params = app.factory_cal.result.params;
        solved.ext = app.factory_cal.result.ext;
        fake_flash_count_reset(&board.flash);
        fake_flash_cut_at(&board.flash, cut, 3, 0xF0);
        cmd("$PMCL,FACTORY,SAVE");
        power_on();
        assert_int_equal(factory_record_load(&board.hal, &got), PARAM_LOADED);
        int is_old = memcmp(&got, &want, sizeof got) == 0, is_new = memcmp(&got, &solved, sizeof got) == 0;
        assert_true(is_old || is_new);
        if (is_new) {
            want = solved; /* the next cut must keep this one */
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_procedure_solved_and_saved),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_locked_refuses_every_write),
        cmocka_unit_test(test_version1_record_migrates),
        cmocka_unit_test(test_factory_area_survives_power_cuts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
