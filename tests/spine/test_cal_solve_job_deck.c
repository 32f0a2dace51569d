/* Issue 15 / 10: the rolling-deck PLANE_CIRCLE solve as job steps.
 * - a turn on a rolling deck (±10° roll, ±6° pitch) through app_poll, then CAL,END: the job
 *   takes more steps than the Gauss–Newton runs have iterations, each leaving the main
 *   loop (samples keep being taken and output), and its result is identical bit for bit
 *   to calib's one-go 2-D start + cal_plane_deck_refine on a copy of the session, and to
 *   the firmware's one-go cal_session_end on another copy;
 * - the deck fit really ran (info.used) and moved the vertical hard iron off the 2-D start's. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "calib/cal_plane_deck.h"
#include "fake_board.h"
#include "firmware/app.h"
#include "firmware/cal_solve_job.h"

static struct fake_board board;
static struct app app;
static uint64_t t_us;
static uint64_t k_sample;
static uint32_t noise_state = 12345u;

#define PI_D 3.14159265358979323846
#define RATE_HZ 50.0
#define TURN_S 60.0
/* Short of 360° so the turn does not end itself: CAL,END comes from the test. */
#define TURN_DEG 345.0

static double noise(double amp)
{
    noise_state = noise_state * 1664525u + 1013904223u;
    return amp * ((double)(noise_state >> 8) / 8388608.0 - 1.0);
}

/* A ship turning while it rolls and pitches; a field of 49.8 µT at 45.6° dip, hard iron
 * (-7.4, -1.5, 6.0) µT with a vertical part a level fit never sees, slight soft iron. */
static void push_sample(void)
{
    double t = (double)k_sample / RATE_HZ;
    double psi = (t < TURN_S ? t / TURN_S : 1.0) * TURN_DEG * PI_D / 180.0;
    double ph = 10.0 * PI_D / 180.0 * sin(2.0 * PI_D * 0.15 * t);
    double th = 6.0 * PI_D / 180.0 * sin(2.0 * PI_D * 0.1 * t);
    double cp = cos(psi), sp = sin(psi), ct = cos(th), st = sin(th), cf = cos(ph), sf = sin(ph);
    /* R_nc = Rz(ψ)·Ry(θ)·Rx(φ); the carrier sees Rᵀ·v. */
    double r[3][3] = {{cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf},
                      {sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf},
                      {-st, ct * sf, ct * cf}};
    double dip = 45.6 * PI_D / 180.0;
    double n[3] = {49.8 * cos(dip), 0.0, 49.8 * sin(dip)};
    double b[3], g[3];
    for (int i = 0; i < 3; i++) {
        b[i] = r[0][i] * n[0] + r[1][i] * n[1] + r[2][i] * n[2];
        g[i] = r[2][i];
    }
    double mx = 1.045 * b[0] + 0.018 * b[1] + 0.02 * b[2] - 7.4 + noise(0.05);
    double my = 0.018 * b[0] + 0.97 * b[1] - 0.015 * b[2] - 1.5 + noise(0.05);
    double mz = 0.02 * b[0] - 0.015 * b[1] + 0.98 * b[2] + 6.0 + noise(0.05);
    struct hal_sample s = fake_sample(t_us, mx, my, mz, g[0] + noise(0.002), g[1] + noise(0.002),
                                      g[2] + noise(0.002));
    t_us += 20000u;
    k_sample++;
    fake_board_push_sample(&board, &s);
}

static void poll_samples(int n)
{
    for (int i = 0; i < n; i++) {
        push_sample();
        app_poll(&app);
    }
}

static void send(const char *line)
{
    fake_board_rx_line(&board, line);
}

static int setup(void **state)
{
    (void)state;
    fake_board_init(&board);
    app_init(&app, &board.hal);
    t_us = 1000000u;
    k_sample = 0;
    noise_state = 12345u;
    return 0;
}

/* calib's one-go solve on the session's inputs, as the plane-circle session calls it. */
static enum cal_reason calib_one_go(const struct cal_session *c, struct cal_result *want, struct cal_deck_info *info)
{
    const struct cal_circle_tracker *t = &c->tracker;
    const float n_acc = (float)(t->samples > 0 ? t->samples : 1);
    const float tilt_rms_deg = sqrtf(t->tilt_sq_sum_deg2 / n_acc);
    assert_true(tilt_rms_deg >= CAL_DECK_MIN_TILT_RMS_DEG);
    struct cal_plane_options opt;
    cal_plane_options_default(&opt);
    const float max_residual_pct = opt.max_residual_pct;
    opt.tilt_limit_deg = CAL_DECK_TILT_LIMIT_DEG;
    opt.max_residual_pct = CAL_DECK_START_MAX_RESIDUAL_PCT;
    opt.circle_max_gap_deg = CAL_DECK_START_MAX_GAP_DEG;
    *want = c->result;
    want->quality.points_used = t->samples;
    want->quality.level_only = 1;
    want->quality.coverage_pct = fminf(100.0f, fabsf(t->unwrapped_deg) / 3.6f);
    struct cal_plane_turn turn;
    cal_plane_turn_make(&t->bins, &c->level_acc, t->tilt_max_deg, &turn);
    turn.hz_roll_ut = cal_deck_hz_est_ut(&c->hz_est);
    enum cal_reason why = cal_plane_circle_solve(&c->plane_acc, &turn, &opt, want);
    assert_int_equal(why, CAL_OK);
    return cal_plane_deck_refine(&c->acc, &c->rot_acc, &turn, 0, tilt_rms_deg,
                                 t->tilt_max_deg, max_residual_pct, CAL_DECK_MAX_GAP_DEG, want, info);
}

static void test_deck_steps_equal_one_go(void **state)
{
    (void)state;
    send("$PMCL,CAL,START,PLANE_CIRCLE");
    poll_samples((int)(TURN_S * RATE_HZ));
    assert_int_equal(app.cal.state, CAL_SESSION_COLLECTING);
    assert_int_equal(app.cal.mode, ONSITE_PLANE_CIRCLE);

    static struct cal_session copy, firmware_copy;
    copy = app.cal;
    firmware_copy = app.cal;
    struct cal_result want;
    struct cal_deck_info want_info;
    enum cal_reason want_why = calib_one_go(&copy, &want, &want_info);
    assert_int_equal(want_why, CAL_OK);
    assert_int_equal(want_info.used, 1);
    assert_int_equal(cal_session_end(&firmware_copy, &app.model), CAL_OK);

    fake_board_tx_clear(&board);
    send("$PMCL,CAL,END");
    int passes = 0;
    uint32_t samples = app.counters.samples;
    while (strstr(board.tx, "$PMCL,CAL,RESULT") == NULL && passes < 400) {
        poll_samples(1);
        passes++;
    }
    print_message("deck solve: %d steps, hz %.3f uT, couplings %d, rotation %d\n", passes,
                  (double)app.cal.result.hard_iron_ut.z, want_info.couplings_fitted, want_info.rotation_fitted);
    /* More steps than one Gauss–Newton run has iterations, plus the prediction's. */
    assert_true(passes > 8 + CAL_DECK_PREDICT_ATTITUDES / CAL_SOLVE_DECK_ATTITUDES_PER_STEP);
    assert_int_equal(app.counters.samples - samples, (uint32_t)passes);   /* samples kept flowing */
    assert_non_null(strstr(board.tx, "$HCHDG"));                          /* output kept its epochs */
    assert_int_equal(app.cal.state, CAL_SESSION_SOLVED);
    assert_int_equal(app.cal.result.quality.reason, CAL_OK);
    /* calib's one go: the fit in the carrier frame (the mounting is the identity here). */
    assert_memory_equal(&app.cal.deck, &want_info, sizeof want_info);
    assert_memory_equal(&app.cal.result.soft_w, &want.soft_w, sizeof want.soft_w);
    assert_memory_equal(&app.cal.result.hard_iron_ut, &want.hard_iron_ut, sizeof want.hard_iron_ut);
    assert_memory_equal(&app.cal.result.quality.heading_error_deg, &want.quality.heading_error_deg, sizeof(float));
    assert_memory_equal(&app.cal.result.quality.field_ut, &want.quality.field_ut, sizeof(float));
    assert_memory_equal(&app.cal.result.quality.dip_deg, &want.quality.dip_deg, sizeof(float));
    assert_memory_equal(&app.cal.result.quality.residual_rms_ut, &want.quality.residual_rms_ut, sizeof(float));
    assert_memory_equal(&app.cal.result.quality.coverage_pct, &want.quality.coverage_pct, sizeof(float));
    /* The firmware's one go: everything, the sensor-frame parameters and figures too. */
    assert_memory_equal(&app.cal.result, &firmware_copy.result, sizeof firmware_copy.result);
    assert_memory_equal(&app.cal.pending, &firmware_copy.pending, sizeof firmware_copy.pending);
    /* The vertical hard iron the roll shows (6 µT; the 2-D start knows none). */
    assert_true(want_info.hz_source == CAL_DECK_HZ_FITTED);
    assert_true(fabsf(app.cal.result.hard_iron_ut.z - 6.0f) < 1.5f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_deck_steps_equal_one_go, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
