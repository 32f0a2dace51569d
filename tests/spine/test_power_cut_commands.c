/*
 * Power cuts with the real records through the real commands (issue 11 item 5): for each
 * of SAVE, CAL,SAVE, CAL,CLEAR, FACTORY,SAVE and FACTORY,CODE, the command is run once to
 * learn its flash operations, then again from the same state with the power cut at every
 * one of them, under three fault models: nothing of the cut operation lands, all of it
 * lands, and the random model of fake_flash.h (per double-word untouched / done / torn;
 * torn programs and partial erases leave random bits and ECC read errors). After each cut
 * the device boots again and must show the old state or the new one — never a mix, never
 * defaults — and the next save through the command set must work and load.
 * Also: wear is spread evenly over the pages of an area.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fake_board.h"
#include "firmware/app.h"
#include "nmea_check.h"

#define D2R 0.017453292519943295

static struct fake_board board;
static struct app app;
static uint64_t t_next_us;

static const char *cmd(const char *line)
{
    fake_board_tx_clear(&board);
    fake_board_rx_line(&board, line);
    app_poll(&app);
    while (app_solve_busy(&app)) {
        app_poll(&app);   /* CAL,END: the solve job's steps, then its RESULT */
    }
    return board.tx;
}

static int reply_is(const char *line, const char *prefix)
{
    return strncmp(cmd(line), prefix, strlen(prefix)) == 0;
}

static void expect(const char *line, const char *prefix)
{
    if (!reply_is(line, prefix)) {
        print_error("%s -> %s (want %s...)\n", line, board.tx, prefix);
        fail();
    }
}

static const char *boot(void)
{
    board.sample_count = 0;
    board.rx_count = 0;
    fake_board_tx_clear(&board);
    app_init(&app, &board.hal);
    return board.tx;
}

/* ---- a SPACE_POINTS session through the main loop ---- */

static uint32_t noise_state = 12345u;
static double noise(double amp)
{
    noise_state = noise_state * 1664525u + 1013904223u;
    return amp * ((double)(noise_state >> 8) / 8388608.0 - 1.0);
}

/* Sensor-frame field and gravity for yaw/pitch/roll (deg): body = Rᵀ·world, R = Rz·Ry·Rx,
 * world NED field (20, 0, 44) µT, gravity-positive (0, 0, 1) g; hard iron (10, −5, 3) µT. */
static struct hal_sample attitude_sample(uint64_t t_us, double yaw, double pitch, double roll)
{
    double cy = cos(yaw * D2R), sy = sin(yaw * D2R), cp = cos(pitch * D2R), sp = sin(pitch * D2R);
    double cr = cos(roll * D2R), sr = sin(roll * D2R);
    double r[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                      {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                      {-sp, cp * sr, cp * cr}};
    const double w_mag[3] = {20.0, 0.0, 44.0}, w_acc[3] = {0.0, 0.0, 1.0}, hard[3] = {10.0, -5.0, 3.0};
    double m[3], a[3];
    for (int i = 0; i < 3; i++) {
        m[i] = hard[i] + noise(0.05);
        a[i] = noise(0.0005);
        for (int k = 0; k < 3; k++) {
            m[i] += r[k][i] * w_mag[k];
            a[i] += r[k][i] * w_acc[k];
        }
    }
    return fake_sample(t_us, m[0], m[1], m[2], a[0], a[1], a[2]);
}

static void hold(int n, double yaw, double pitch, double roll)
{
    for (int i = 0; i < n; i++) {
        struct hal_sample s = attitude_sample(t_next_us, yaw, pitch, roll);
        t_next_us += 20000u; /* 50 Hz */
        assert_true(fake_board_push_sample(&board, &s));
        app_poll(&app);
    }
}

/* START, 14 points spread over the sphere, END: leaves a solved OK result. */
static void solve_space_points(void)
{
    static const double att[][3] = {{0, 0, 0},     {90, 0, 0},     {180, 0, 0},    {270, 0, 0},     {45, 50, 0},
                                    {135, -50, 0}, {225, 0, 50},   {315, 0, -50},  {0, 70, 30},     {180, -70, -30},
                                    {90, 30, 120}, {270, -30, -120}, {0, 0, 180}, {135, 20, 160}};
    t_next_us = board.now_us + 1000000u;
    expect("$PMCL,CAL,START,SPACE_POINTS", "$PMCL,ACK,CAL,START");
    for (unsigned i = 0; i < sizeof att / sizeof att[0]; i++) {
        hold(25, att[i][0], att[i][1], att[i][2]);
        expect("$PMCL,CAL,POINT", "$PMCL,ACK,CAL,POINT");
        hold(60, att[i][0], att[i][1], att[i][2]);
    }
    expect("$PMCL,CAL,END", "$PMCL,CAL,RESULT,OK,");
}

/* ---- the cases ---- */

struct cut_case {
    const char *name;
    void (*prepare)(void);  /* fresh board, old state stored, the command's RAM state set */
    const char *command;
    const char *store;      /* ",CFG," ... in the banner */
    int (*observe)(void);   /* after a reboot: 0 old state, 1 new state, -1 anything else */
    const char *again[4];   /* after the reboot: a save through the commands that must work */
};

static void prep_save(void)
{
    fake_board_init(&board);
    boot();
    expect("$PMCL,SET,RATE,5", "$PMCL,ACK,");
    expect("$PMCL,SAVE", "$PMCL,ACK,SAVE");
    expect("$PMCL,SET,RATE,8", "$PMCL,ACK,");
}
static int obs_save(void)
{
    if (reply_is("$PMCL,GET,RATE", "$PMCL,ACK,GET,RATE,5*")) {
        return 0;
    }
    return reply_is("$PMCL,GET,RATE", "$PMCL,ACK,GET,RATE,8*") ? 1 : -1;
}

static void prep_cal_save(void)
{
    fake_board_init(&board);
    boot();
    expect("$PMCL,CAL,CLEAR", "$PMCL,ACK,CAL,CLEAR"); /* an explicit "none" record is the old state */
    solve_space_points();
}
static int obs_cal(int none_is_new)
{
    int none = reply_is("$PMCL,GET,CAL", "$PMCL,ACK,GET,CAL,NONE,0,");
    int space = !none && reply_is("$PMCL,GET,CAL", "$PMCL,ACK,GET,CAL,SPACE_POINTS,14,");
    if (!none && !space) {
        return -1;
    }
    return none == none_is_new;
}
static int obs_cal_save(void) { return obs_cal(0); }

static void prep_cal_clear(void)
{
    prep_cal_save();
    expect("$PMCL,CAL,SAVE", "$PMCL,ACK,CAL,SAVE");
}
static int obs_cal_clear(void) { return obs_cal(1); }

static void prep_factory_save(void)
{
    fake_board_init(&board);
    boot();
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,SET,MAG_GAIN,1.1,0.9,1.05", "$PMCL,ACK,");
    expect("$PMCL,FACTORY,CODE,SECRET7", "$PMCL,ACK,FACTORY,CODE");
    expect("$PMCL,FACTORY,SAVE", "$PMCL,ACK,FACTORY,SAVE");
    expect("$PMCL,FACTORY,SET,MAG_GAIN,1.2,0.8,1.0", "$PMCL,ACK,");
}
static int obs_factory_save(void)
{
    if (!reply_is("$PMCL,FACTORY,UNLOCK,SECRET7", "$PMCL,ACK,FACTORY,UNLOCK*")) {
        return -1;
    }
    if (reply_is("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,FACTORY,GET,MAG_GAIN,1.100000,0.900000,1.050000*")) {
        return 0;
    }
    return reply_is("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,FACTORY,GET,MAG_GAIN,1.200000,0.800000,1.000000*") ? 1
                                                                                                                : -1;
}

static void prep_factory_code(void)
{
    prep_factory_save();
    expect("$PMCL,FACTORY,RESET", "$PMCL,ACK,"); /* unsaved RAM change CODE must not store */
}
static int obs_factory_code(void)
{
    int which;
    if (reply_is("$PMCL,FACTORY,UNLOCK,SECRET7", "$PMCL,ACK,FACTORY,UNLOCK*")) {
        which = 0;
    } else if (reply_is("$PMCL,FACTORY,UNLOCK,NEWCODE", "$PMCL,ACK,FACTORY,UNLOCK*")) {
        which = 1;
    } else {
        return -1;
    }
    /* Either way the stored parameters are the ones saved before. */
    return reply_is("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,FACTORY,GET,MAG_GAIN,1.100000,0.900000,1.050000*") ? which
                                                                                                                 : -1;
}

static const struct cut_case cases[] = {
    {"SAVE", prep_save, "$PMCL,SAVE", ",CFG,", obs_save, {"$PMCL,SET,RATE,2", "$PMCL,SAVE", NULL}},
    {"CAL,SAVE", prep_cal_save, "$PMCL,CAL,SAVE", ",CAL,", obs_cal_save, {"$PMCL,CAL,CLEAR", NULL}},
    {"CAL,CLEAR", prep_cal_clear, "$PMCL,CAL,CLEAR", ",CAL,", obs_cal_clear, {"$PMCL,CAL,CLEAR", NULL}},
    {"FACTORY,SAVE", prep_factory_save, "$PMCL,FACTORY,SAVE", ",FAC,", obs_factory_save,
     {"$PMCL,FACTORY,SAVE", NULL}},
    {"FACTORY,CODE", prep_factory_code, "$PMCL,FACTORY,CODE,NEWCODE", ",FAC,", obs_factory_code,
     {"$PMCL,FACTORY,CODE,THIRD3", NULL}},
};

/* What a snapshot holds: the whole device (RAM and flash) just before the command. */
static struct app snap_app;
static struct fake_flash snap_flash;
static uint64_t snap_now;

static void take_snapshot(void)
{
    snap_app = app;
    snap_flash = board.flash;
    snap_now = board.now_us;
}

static void restore_snapshot(void)
{
    app = snap_app;
    board.flash = snap_flash;
    board.now_us = snap_now;
    board.sample_count = 0;
    board.rx_count = 0;
}

enum { MODEL_NONE_LANDS, MODEL_ALL_LANDS, MODEL_RANDOM_FIRST };
#define RANDOM_SEEDS 6

static void run_case(const struct cut_case *c, unsigned *cuts_total)
{
    c->prepare();
    take_snapshot();
    /* Learn the operations of the command, uncut; it must succeed. */
    fake_flash_count_reset(&board.flash);
    const char *r = cmd(c->command);
    assert_true(strncmp(r, "$PMCL,ACK,", 10) == 0);
    const uint32_t nops = board.flash.ops;
    assert_true(nops >= 3 && nops < FAKE_FLASH_LOG_MAX);
    boot();
    assert_int_equal(c->observe(), 1);

    unsigned cuts = 0, saw_old = 0, saw_new = 0, ecc_cases = 0;
    for (uint32_t op = 0; op < nops; op++) {
        for (int model = 0; model < MODEL_RANDOM_FIRST + RANDOM_SEEDS; model++) {
            restore_snapshot();
            const int is_erase = board.flash.log[op].is_erase;
            if (model == MODEL_NONE_LANDS) {
                fake_flash_cut_at(&board.flash, op, 0, 0);
            } else if (model == MODEL_ALL_LANDS) {
                fake_flash_cut_at(&board.flash, op, is_erase ? board.flash.nv.page_size : board.flash.log[op].len, 0);
            } else {
                fake_flash_cut_random(&board.flash, op, (uint64_t)(op * 131u + (uint32_t)model));
            }
            (void)cmd(c->command); /* the reply is lost with the power */
            assert_true(board.flash.powered_off);
            fake_flash_power_on(&board.flash);
            ecc_cases += fake_flash_ecc_bad_units(&board.flash) > 0;
            cuts++;

            const char *banner = boot();
            const char *st = strstr(banner, c->store);
            assert_non_null(st);
            if (strncmp(st + strlen(c->store), "OK", 2) != 0) {
                print_error("%s cut at op %u model %d: %s", c->name, op, model, banner);
                fail();
            }
            int seen = c->observe();
            if (seen < 0) {
                print_error("%s cut at op %u model %d: neither old nor new state\n", c->name, op, model);
                fail();
            }
            if (seen == 1) {
                saw_new++;
            } else {
                saw_old++;
            }
            /* Life goes on: the next save through the commands works and loads. */
            if (strcmp(c->store, ",FAC,") == 0 && !reply_is("$PMCL,FACTORY,GET,MAG_GAIN", "$PMCL,ACK,")) {
                expect(seen ? "$PMCL,FACTORY,UNLOCK,NEWCODE" : "$PMCL,FACTORY,UNLOCK,SECRET7", "$PMCL,ACK,");
            }
            for (int k = 0; c->again[k] != NULL; k++) {
                expect(c->again[k], "$PMCL,ACK,");
            }
            banner = boot();
            st = strstr(banner, c->store);
            assert_true(strncmp(st + strlen(c->store), "OK", 2) == 0);
        }
    }
    /* A cut before the commit keeps the old record; only a commit that landed gives the new. */
    assert_true(saw_old > 0);
    assert_true(saw_new > 0);
    assert_true(ecc_cases > 0);
    print_message("%-13s %u flash ops, %u cuts: old %u / new %u, %u with ECC errors\n", c->name, nops, cuts, saw_old,
                  saw_new, ecc_cases);
    *cuts_total += cuts;
}

static void test_power_cut_every_step(void **state)
{
    (void)state;
    unsigned total = 0;
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        run_case(&cases[i], &total);
    }
    print_message("power-cut points walked: %u\n", total);
}

/* Reads that fail (ECC) on the page holding the newest record: boot falls back to the
 * other page's record instead of trusting or crashing; a save then repairs the area. */
static void test_ecc_error_on_newest_record(void **state)
{
    (void)state;
    fake_board_init(&board);
    boot();
    expect("$PMCL,SET,RATE,5", "$PMCL,ACK,");
    expect("$PMCL,SAVE", "$PMCL,ACK,SAVE");
    expect("$PMCL,SET,RATE,8", "$PMCL,ACK,");
    fake_flash_count_reset(&board.flash);
    expect("$PMCL,SAVE", "$PMCL,ACK,SAVE");
    /* The save began by erasing its page: that page holds the newest record. */
    assert_true(board.flash.log[0].is_erase);
    const uint32_t newest = board.flash.log[0].addr / board.flash.nv.page_size;
    assert_true(newest == 4u || newest == 5u);
    expect("$PMCL,GET,RATE", "$PMCL,ACK,GET,RATE,8*");
    board.flash.ecc_bad[newest * board.flash.nv.page_size / 8u + 5u] = 1; /* inside the payload */
    const char *banner = boot();
    assert_non_null(strstr(banner, ",CFG,OK,"));
    expect("$PMCL,GET,RATE", "$PMCL,ACK,GET,RATE,5*");
    assert_true(board.flash.ecc_errors > 0);
    expect("$PMCL,SET,RATE,2", "$PMCL,ACK,");
    expect("$PMCL,SAVE", "$PMCL,ACK,SAVE");
    boot();
    expect("$PMCL,GET,RATE", "$PMCL,ACK,GET,RATE,2*");
    /* Both pages unreadable: CORRUPT and defaults, and still a working device. */
    board.flash.ecc_bad[4u * board.flash.nv.page_size / 8u] = 1;
    board.flash.ecc_bad[5u * board.flash.nv.page_size / 8u] = 1;
    banner = boot();
    assert_non_null(strstr(banner, ",CFG,CORRUPT,"));
    expect("$PMCL,GET,RATE", "$PMCL,ACK,GET,RATE,10*");
    expect("$PMCL,SAVE", "$PMCL,ACK,SAVE");
    assert_non_null(strstr(boot(), ",CFG,OK,"));
}

/* Wear: saves through the commands spread erases evenly over every page of the area, and
 * touch no other area. */
static void test_wear_spread(void **state)
{
    (void)state;
    fake_board_init(&board);
    boot();
    expect("$PMCL,FACTORY,UNLOCK,MCL601", "$PMCL,ACK,");
    for (int i = 0; i < 101; i++) {
        expect(i % 2 ? "$PMCL,SET,RATE,5" : "$PMCL,SET,RATE,10", "$PMCL,ACK,");
        expect("$PMCL,SAVE", "$PMCL,ACK,SAVE");
        expect("$PMCL,CAL,CLEAR", "$PMCL,ACK,");
        if (i % 10 == 0) {
            expect("$PMCL,FACTORY,SAVE", "$PMCL,ACK,");
        }
    }
    const uint32_t *e = board.flash.page_erases;
    print_message("erases per page: factory %u %u, on-site %u %u, config %u %u, spare %u %u\n", e[0], e[1], e[2], e[3],
                  e[4], e[5], e[6], e[7]);
    assert_int_equal(e[0] + e[1], 11);
    assert_int_equal(e[2] + e[3], 101);
    assert_int_equal(e[4] + e[5], 101);
    assert_true(e[0] >= 5 && e[1] >= 5);
    assert_true(e[2] >= 50 && e[3] >= 50);
    assert_true(e[4] >= 50 && e[5] >= 50);
    assert_int_equal(e[6] + e[7], 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_power_cut_every_step),
        cmocka_unit_test(test_ecc_error_on_newest_record),
        cmocka_unit_test(test_wear_spread),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
