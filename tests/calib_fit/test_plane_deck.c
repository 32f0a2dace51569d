/* The rolling-deck plane fit (cal_plane_deck.h) and the plane modes' reported figure
 * (cal_plane_predict.h) against known distortions: a turn on a deck that rolls and pitches
 * determines the vertical hard iron, the vertical soft-iron couplings and the rotation
 * about the vertical; a level turn determines none of them; linear acceleration is refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "calib/attitude.h"
#include "calib/cal_coverage.h"
#include "calib/cal_plane.h"
#include "calib/cal_plane_deck.h"
#include "calib/cal_plane_predict.h"
#include "calib/cal_rotation_acc.h"
#include "calib/ellipsoid_fit.h"
#include "calib/linalg.h"
#include "calib/onsite_correction.h"
#include "synth.h"

#define PI 3.14159265358979323846

/* A general 3-D correction A = Rz(rot)·W (W symmetric, with vertical couplings) and a hard
 * iron with a large vertical part. */
static double deck_dip_deg = 45.6;      /* the field's dip (a test may change it) */
static double deck_noise_ut = 0.03;     /* magnetometer noise per axis */

static void deck_distortion(struct synth_distortion *d, double rot_deg)
{
    synth_identity_distortion(d, 49.8, deck_dip_deg);
    const double w[3][3] = {{1.06, 0.03, -0.025}, {0.03, 0.95, 0.02}, {-0.025, 0.02, 1.03}};
    const double c = cos(rot_deg * PI / 180.0), s = sin(rot_deg * PI / 180.0);
    const double r[3][3] = {{c, -s, 0.0}, {s, c, 0.0}, {0.0, 0.0, 1.0}};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            d->w[i][j] = w[i][j];
            d->r[i][j] = r[i][j];
            d->a[i][j] = 0.0;
            for (int k = 0; k < 3; k++) {
                d->a[i][j] += r[i][k] * w[k][j];
            }
        }
    }
    /* s = a⁻¹ by cofactors. */
    const double(*a)[3] = d->a;
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
            d->s[i][j] = (a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1]) / det;
        }
    }
    d->h[0] = -7.4;
    d->h[1] = -1.5;
    d->h[2] = 6.0;
}

struct turn {
    struct ellipse_acc level;
    struct ellipsoid_acc mag;
    struct cal_rotation_acc dip;
    struct cal_circle_tracker tracker;      /* heading bins */
    struct cal_plane_level_acc level_sums;  /* mean vertical */
    float tilt_sq, tilt_max;
    int n;
};

/* A 60 s full turn at 50 Hz, rolling ±roll_deg at 0.15 Hz and pitching ±pitch_deg at
 * 0.1 Hz; accel_tilt_deg: a random tilt error of that RMS on each accelerometer sample
 * (linear acceleration across gravity), 0 for none. */
static void deck_turn(const struct synth_distortion *d, double roll_deg, double pitch_deg, double accel_tilt_deg,
                      unsigned long long seed, struct turn *t)
{
    struct synth_rng rng;
    synth_seed(&rng, seed);
    ellipse_acc_init(&t->level, 0.0f);
    ellipsoid_acc_init(&t->mag, 0.0f);
    cal_rotation_acc_init(&t->dip, 0.0f);
    cal_circle_tracker_init(&t->tracker);
    cal_plane_level_acc_init(&t->level_sums);
    t->tilt_sq = t->tilt_max = 0.0f;
    t->n = 0;
    for (int k = 0; k < 3000; k++) {
        double ts = k / 50.0;
        double heading = 6.0 * ts, roll = roll_deg * sin(2.0 * PI * 0.15 * ts);
        double pitch = pitch_deg * sin(2.0 * PI * 0.1 * ts);
        double c[3][3], b[3], g[3], m[3];
        synth_euler_to_c(heading, pitch, roll, c);
        synth_body(d, c, b, g);
        synth_measure(d, b, deck_noise_ut, &rng, m);
        if (accel_tilt_deg > 0.0) {
            double ex = synth_gauss(&rng) * accel_tilt_deg * PI / 180.0, ey = synth_gauss(&rng) * accel_tilt_deg * PI / 180.0;
            double gx = g[0] + ey * g[2], gy = g[1] - ex * g[2], gz = g[2] - ey * g[0] + ex * g[1];
            g[0] = gx;
            g[1] = gy;
            g[2] = gz;
        }
        vec3f_t mf = vec3f((float)m[0], (float)m[1], (float)m[2]);
        vec3f_t gf = vec3f((float)g[0], (float)g[1], (float)g[2]);
        struct attitude att;
        attitude_compute(gf, mf, &att);
        ellipse_acc_add(&t->level, att.level_mag.x, att.level_mag.y);
        ellipsoid_acc_add(&t->mag, mf);
        cal_rotation_acc_add(&t->dip, mf, gf);
        (void)cal_circle_tracker_add(&t->tracker, att.level_mag.x, att.level_mag.y, att.pitch_deg, att.roll_deg,
                                     CAL_DECK_TILT_LIMIT_DEG);
        cal_plane_level_acc_add(&t->level_sums, mf, gf);
        float tilt = fmaxf(fabsf(att.pitch_deg), fabsf(att.roll_deg));
        t->tilt_sq += att.pitch_deg * att.pitch_deg + att.roll_deg * att.roll_deg;
        t->tilt_max = fmaxf(t->tilt_max, tilt);
        t->n++;
    }
}

/* The session's 2-D start (deck limits): turn and res filled. */
static enum cal_reason solve_start(const struct turn *t, struct cal_plane_turn *turn, struct cal_result *res)
{
    struct cal_plane_options opt;
    cal_plane_options_default(&opt);
    opt.tilt_limit_deg = CAL_DECK_TILT_LIMIT_DEG;
    opt.max_residual_pct = 10.0f;
    opt.circle_max_gap_deg = 360.0f;
    cal_plane_turn_make(&t->tracker.bins, &t->level_sums, t->tilt_max, turn);
    return cal_plane_circle_solve(&t->level, turn, &opt, res);
}

/* The session's sequence: 2-D start, then the deck fit. */
static enum cal_reason solve_turn_limit(const struct turn *t, float max_residual_pct, struct cal_result *res,
                                       struct cal_deck_info *info)
{
    struct cal_plane_turn turn;
    enum cal_reason r = solve_start(t, &turn, res);
    if (r != CAL_OK) {
        return r;
    }
    r = cal_plane_deck_refine(&t->mag, &t->dip, &turn, 0,
                              sqrtf(t->tilt_sq / (float)t->n), t->tilt_max, max_residual_pct, 45.0f, res, info);
    printf("deck fit: %s, residual %.3f %%, dip rms %.4f, hz %.3f, couplings %d, rotation %d\n",
           cal_reason_name(r), (double)res->quality.residual_pct, (double)info->dip_rms,
           (double)res->hard_iron_ut.z, info->couplings_fitted, info->rotation_fitted);
    return r;
}

static enum cal_reason solve_turn(const struct turn *t, struct cal_result *res, struct cal_deck_info *info)
{
    return solve_turn_limit(t, 2.0f, res, info);
}

/* Largest heading error of the correction over 12 headings at level and at ±10° of roll
 * and pitch (clean readings). */
static double max_error_deg(const struct synth_distortion *d, const struct onsite_params *p, double tilt_deg)
{
    double worst = 0.0;
    const double att[5][2] = {{0, 0}, {tilt_deg, 0}, {-tilt_deg, 0}, {0, tilt_deg}, {0, -tilt_deg}};
    for (int a = 0; a < 5; a++) {
        for (int k = 0; k < 12; k++) {
            double c[3][3], b[3], g[3], m[3];
            synth_euler_to_c(30.0 * k + 5.0, att[a][0], att[a][1], c);
            synth_body(d, c, b, g);
            synth_measure(d, b, 0.0, NULL, m);
            vec3f_t mc = onsite_apply(p, vec3f((float)m[0], (float)m[1], (float)m[2]));
            struct attitude out;
            attitude_compute(vec3f((float)g[0], (float)g[1], (float)g[2]), mc, &out);
            double e = fabs(synth_angle_diff_deg(out.heading_deg, synth_heading_deg(g, b)));
            worst = fmax(worst, e);
        }
    }
    return worst;
}

static struct turn turn_buf;

/* ±10° roll, ±6° pitch, 1° of rotation about the vertical: every term is determined, the
 * heading is right within ±10° and the reported figure is of the size of the error. */
static void rolling_deck_determines_vertical_terms(void **state)
{
    (void)state;
    struct synth_distortion d;
    deck_distortion(&d, 1.0);
    deck_turn(&d, 10.0, 6.0, 0.0, 11, &turn_buf);
    struct cal_result res;
    struct cal_deck_info info;
    assert_int_equal(solve_turn(&turn_buf, &res, &info), CAL_OK);
    assert_int_equal(info.hz_source, CAL_DECK_HZ_FITTED);
    assert_int_equal(info.couplings_fitted, 5);
    assert_int_equal(info.rotation_fitted, 1);
    assert_true(info.hz_assumed_deg == 0.0f);   /* fitted: nothing assumed */
    assert_true(fabsf(res.hard_iron_ut.z - 6.0f) < 0.2f);
    assert_true(fabsf(res.hard_iron_ut.x + 7.4f) < 0.1f && fabsf(res.hard_iron_ut.y + 1.5f) < 0.1f);
    double err = max_error_deg(&d, &res.params, 10.0);
    printf("deck ±10/±6, 1° rotation: max error %.3f deg, sigma %.3f deg, hz %.3f (std %.3f)\n", err,
           (double)info.heading_sigma_deg, (double)res.hard_iron_ut.z, (double)info.hz_std_ut);
    assert_true(err < 0.1);
    float reported = cal_plane_predict_max_deg(info.heading_sigma_deg, &res.params.a, 0.0f, 1, 1);
    assert_true(reported > 0.0f && 0.5 * reported - 0.02 <= err && err <= 1.5 * reported + 0.02);
}

/* The same iron without rotation, a gentle ±5° roll: still determined, still right. */
static void gentle_roll_is_enough(void **state)
{
    (void)state;
    struct synth_distortion d;
    deck_distortion(&d, 0.0);
    deck_turn(&d, 5.0, 0.0, 0.0, 12, &turn_buf);
    struct cal_result res;
    struct cal_deck_info info;
    assert_int_equal(solve_turn(&turn_buf, &res, &info), CAL_OK);
    assert_int_equal(info.hz_source, CAL_DECK_HZ_FITTED);
    double err = max_error_deg(&d, &res.params, 10.0);
    printf("deck ±5 roll: max error %.3f deg within ±10\n", err);
    assert_true(err < 0.15);
}

/* A level turn cannot see hz, the couplings or the rotation: the deck fit does not run,
 * the 2-D result stands (hz at its prior, 0 here) and says so; at 10° of roll the unseen
 * 6 µT of hz shows (≈ 6·sin 10°/34.9 rad ≈ 1.7°). */
static void level_turn_determines_none(void **state)
{
    (void)state;
    struct synth_distortion d;
    deck_distortion(&d, 0.0);
    deck_turn(&d, 0.0, 0.0, 0.0, 13, &turn_buf);
    struct cal_result res;
    struct cal_deck_info info;
    assert_int_equal(solve_turn(&turn_buf, &res, &info), CAL_OK);
    assert_int_equal(info.used, 0);
    assert_int_equal(info.hz_source, CAL_DECK_HZ_ZERO);
    assert_int_equal(info.rotation_fitted, 0);
    assert_int_equal(info.couplings_fitted, 0);
    assert_true(fabsf(res.hard_iron_ut.z) < 1e-6f);
    assert_true(max_error_deg(&d, &res.params, 0.0) < 0.05);
    assert_true(max_error_deg(&d, &res.params, 10.0) > 1.0);
}

/* Linear acceleration across gravity (1.5° RMS of tilt error, ≈ 26 mg) is refused. */
static void acceleration_refused(void **state)
{
    (void)state;
    struct synth_distortion d;
    deck_distortion(&d, 0.0);
    deck_turn(&d, 10.0, 6.0, 1.5, 14, &turn_buf);
    struct cal_result res;
    struct cal_deck_info info;
    assert_int_equal(solve_turn(&turn_buf, &res, &info), CAL_FAIL_ACCELERATION);
    assert_true(info.dip_rms > CAL_DECK_MAX_DIP_RMS);
}

/* Too few samples: refused, not solved from nothing. */
static void too_few_samples(void **state)
{
    (void)state;
    struct ellipsoid_acc mag;
    struct cal_rotation_acc dip;
    ellipsoid_acc_init(&mag, 0.0f);
    cal_rotation_acc_init(&dip, 0.0f);
    vec3f_t m[5] = {{30, 0, 30}, {0, 30, 30}, {-30, 0, 30}, {0, -30, 30}, {21, 21, 30}};
    vec3f_t g[5] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    struct cal_turn_bins bins;
    struct cal_plane_level_acc sums;
    cal_turn_bins_init(&bins);
    cal_turn_bins_fill(&bins, 0.0f, 360.0f);
    cal_plane_level_acc_init(&sums);
    for (int i = 0; i < 5; i++) {
        ellipsoid_acc_add(&mag, m[i]);
        cal_rotation_acc_add(&dip, m[i], g[i]);
        cal_plane_level_acc_add(&sums, m[i], g[i]);
    }
    struct cal_plane_turn turn;
    cal_plane_turn_make(&bins, &sums, 0.0f, &turn);
    struct cal_result res;
    memset(&res, 0, sizeof res);
    res.soft_w = mat3f_identity();
    res.quality.field_ut = 30.0f;
    struct cal_deck_info info;
    assert_int_equal(cal_plane_deck_refine(&mag, &dip, &turn, 0, 5.0f, 10.0f, 2.0f, 45.0f, &res, &info),
                     CAL_FAIL_TOO_FEW_POINTS);
}

/* The reported figure: the rotation allowance from the anisotropy, in quadrature with the
 * fit's own term; a determined rotation drops the allowance. */
static void predicted_figure_parts(void **state)
{
    (void)state;
    mat3f_t iso = mat3f_identity();
    assert_true(fabsf(cal_plane_rotation_term_deg(&iso)) < 1e-6f);
    /* axes 1.1 and 1.0: (1.1 − 1) × 0.025 rad. */
    mat3f_t w = {{{1.1f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    float rot = cal_plane_rotation_term_deg(&w);
    assert_float_equal(rot, 0.1f * CAL_PLANE_ROT_PER_ANISOTROPY * 57.29578f, 1e-4f);
    float fit = 0.02f;
    float expect = sqrtf((CAL_PREDICT_MAX_FACTOR * fit) * (CAL_PREDICT_MAX_FACTOR * fit) + rot * rot);
    assert_float_equal(cal_plane_predict_max_deg(fit, &w, 0.0f, 0, 0), expect, 1e-5f);
    assert_float_equal(cal_plane_predict_max_deg(fit, &w, 0.0f, 1, 0), CAL_PREDICT_MAX_FACTOR * fit, 1e-6f);
    assert_float_equal(cal_plane_predict_max_deg(fit, &w, 0.0f, 1, 1), CAL_PLANE_DECK_MAX_FACTOR * fit, 1e-6f);
    /* A 180° heading gap quadruples the fit's term. */
    assert_float_equal(cal_plane_predict_max_deg(fit, &w, 180.0f, 1, 0), 4.0f * CAL_PREDICT_MAX_FACTOR * fit, 1e-5f);
    assert_true(isnan(cal_plane_predict_max_deg(NAN, &w, 0.0f, 0, 0)));
}

/* The noise bias (cal_plane_deck.h): at 70° of dip the field noise in both blocks shrinks
 * the fit's vertical row, and the heading at ±10° shows it: the plain least-squares fit is
 * 2.6-2.8° off on these turns at 200 nT (0.7° from its covariance alone). With the noise's
 * share taken out of the objective the fit is within 1° of the true distortion on every
 * seed, the correction's size (shift_deg) goes as σ² (200 nT about 4× 100 nT: a bias, a
 * spread would go as σ), and the figure, which no longer carries the removed bias, still
 * bounds the error (0.5-1.5×, +0.08° over four turns). */
static void noise_bias_removed_at_high_dip(void **state)
{
    (void)state;
    struct synth_distortion d;
    deck_dip_deg = 70.0;
    deck_distortion(&d, 0.0);
    double shift[2] = {0.0, 0.0}, err_sum = 0.0, rep_sum = 0.0;
    const double noise[2] = {0.1, 0.2};
    for (int ni = 0; ni < 2; ni++) {
        deck_noise_ut = noise[ni];
        for (unsigned long long seed = 21; seed < 25; seed++) {
            deck_turn(&d, 10.0, 6.0, 0.0, seed, &turn_buf);
            struct cal_result res;
            struct cal_deck_info info;
            assert_int_equal(solve_turn(&turn_buf, &res, &info), CAL_OK);
            assert_int_equal(info.debiased, 1);
            shift[ni] += info.shift_deg;
            if (ni == 1) {
                double err = max_error_deg(&d, &res.params, 10.0);
                float reported = cal_plane_predict_max_deg(info.heading_sigma_deg, &res.params.a, 0.0f,
                                                           info.rotation_fitted, 1);
                printf("dip 70, 200 nT, seed %llu: max error %.3f within ±10, correction %.3f, reported %.3f\n", seed,
                       err, (double)info.shift_deg, (double)reported);
                assert_true(err <= 1.0);
                err_sum += err;
                rep_sum += reported;
            }
        }
    }
    deck_dip_deg = 45.6;
    deck_noise_ut = 0.03;
    printf("correction 100 nT %.3f, 200 nT %.3f (ratio %.2f); mean error %.3f, reported %.3f\n", shift[0] / 4,
           shift[1] / 4, shift[1] / shift[0], err_sum / 4, rep_sum / 4);
    assert_true(shift[1] / shift[0] > 3.5 && shift[1] / shift[0] < 7.0);
    assert_true(0.5 * rep_sum - 0.08 <= err_sum && err_sum <= 1.5 * rep_sum + 0.08);
}

/* A well-determined correction is kept whatever float32 rounding does to its last steps:
 * at 65° of dip and 250 nT the DEBIAS steps contract ~0.07 per iteration and then wander
 * at 1e-5..6e-5; judged against an absolute 1e-5, 9 of 19 such turns kept their plain
 * 2.0-2.5° error. Every turn that calibrates must keep its correction and come within
 * 0.7° of the truth within ±10° (0.21-0.59° measured). */
static void debias_converges_under_rounding(void **state)
{
    (void)state;
    struct synth_distortion d;
    deck_dip_deg = 65.0;
    deck_noise_ut = 0.25;
    deck_distortion(&d, 0.0);
    int calibrated = 0;
    for (unsigned long long seed = 1; seed <= 12; seed++) {
        deck_turn(&d, 10.0, 6.0, 0.0, seed, &turn_buf);
        struct cal_result res;
        struct cal_deck_info info;
        if (solve_turn(&turn_buf, &res, &info) != CAL_OK) {
            continue;   /* a coverage refusal at this noise is not this test's subject */
        }
        calibrated++;
        const double err = max_error_deg(&d, &res.params, 10.0);
        printf("dip 65, 250 nT, seed %llu: debiased %d, max error %.3f\n", seed, info.debiased, err);
        assert_int_equal(info.debiased, 1);
        assert_true(err <= 0.7);
    }
    assert_true(calibrated >= 8);
    deck_dip_deg = 45.6;
    deck_noise_ut = 0.03;
}

/* A correction the guard keeps but FINISH's residual limit would refuse gives the plain
 * solution back, not a failed calibration. ±10° / ±6° turns at 70° of dip and 200 nT (a
 * correction of ~2.7°), under a limit just below the corrected residual: the plain
 * solution's residual (a measure of the horizontal field, not the fit's objective) can lie
 * on either side of it. Below: the turn calibrates, uncorrected, within the limit, and its
 * figure carries the rejected correction (the shift); above: RESIDUAL_TOO_LARGE with that
 * residual. Both must happen among the seeds, and never anything else. */
static void refused_correction_keeps_the_plain_solution(void **state)
{
    (void)state;
    struct synth_distortion d;
    deck_dip_deg = 70.0;
    deck_noise_ut = 0.2;
    deck_distortion(&d, 0.0);
    int kept_plain = 0, refused = 0;
    for (unsigned long long seed = 21; seed < 29; seed++) {
        deck_turn(&d, 10.0, 6.0, 0.0, seed, &turn_buf);
        struct cal_result res_c;
        struct cal_deck_info info_c;
        if (solve_turn_limit(&turn_buf, 10.0f, &res_c, &info_c) != CAL_OK || !info_c.debiased) {
            continue;
        }
        const float limit = 0.999f * res_c.quality.residual_pct;
        struct cal_result res;
        struct cal_deck_info info;
        const enum cal_reason why = solve_turn_limit(&turn_buf, limit, &res, &info);
        if (why == CAL_FAIL_RESIDUAL_TOO_LARGE) {
            assert_true(res.quality.residual_pct > limit);
            refused++;
            continue;
        }
        assert_int_equal(why, CAL_OK);
        assert_int_equal(info.debiased, 0);
        assert_true(res.quality.residual_pct <= limit);
        const double err = max_error_deg(&d, &res.params, 10.0);
        const float reported_c = cal_plane_predict_max_deg(info_c.heading_sigma_deg, &res_c.params.a, 0.0f,
                                                           info_c.rotation_fitted, 1);
        const float reported = cal_plane_predict_max_deg(info.heading_sigma_deg, &res.params.a, 0.0f,
                                                         info.rotation_fitted, 1);
        printf("seed %llu, refused correction: residual %.3f %% (corrected %.3f %%), max error %.3f, shift %.3f, "
               "reported %.3f (corrected %.3f)\n",
               seed, (double)res.quality.residual_pct, (double)res_c.quality.residual_pct, err,
               (double)info.shift_deg, (double)reported, (double)reported_c);
        assert_true(info.shift_deg > 0.5f);   /* the rejected correction's size is in the figure */
        assert_true(reported >= 0.5 * err && reported > reported_c);
        kept_plain++;
    }
    printf("plain solution kept %d, refused %d\n", kept_plain, refused);
    assert_true(kept_plain >= 1 && refused >= 1);
    deck_dip_deg = 45.6;
    deck_noise_ut = 0.03;
}

/* Heading difference (deg) between two corrections over 12 headings at level and at +tilt
 * of roll and of pitch (clean readings of d), the largest. */
static double max_heading_difference_deg(const struct synth_distortion *d, const struct onsite_params *p1,
                                         const struct onsite_params *p2, double tilt_deg)
{
    double worst = 0.0;
    const double att[3][2] = {{0, 0}, {0, tilt_deg}, {tilt_deg, 0}};
    for (int a = 0; a < 3; a++) {
        for (int k = 0; k < 12; k++) {
            double c[3][3], b[3], g[3], m[3];
            synth_euler_to_c(30.0 * k, att[a][0], att[a][1], c);
            synth_body(d, c, b, g);
            synth_measure(d, b, 0.0, NULL, m);
            const vec3f_t mag_carrier_ut = vec3f((float)m[0], (float)m[1], (float)m[2]);
            const vec3f_t acc_carrier_g = vec3f((float)g[0], (float)g[1], (float)g[2]);
            struct attitude o1, o2;
            attitude_compute(acc_carrier_g, onsite_apply(p1, mag_carrier_ut), &o1);
            attitude_compute(acc_carrier_g, onsite_apply(p2, mag_carrier_ut), &o2);
            worst = fmax(worst, fabs(synth_angle_diff_deg(o1.heading_deg, o2.heading_deg)));
        }
    }
    return worst;
}

/* The calm deck of the held-hz tests: ±2° roll, ±1° pitch, 65° of dip, 100 nT, hz 20 µT
 * with 25 µT horizontally (into turn_buf). */
static void calm_turn(struct synth_distortion *d)
{
    deck_dip_deg = 65.0;
    deck_noise_ut = 0.1;
    deck_distortion(d, 0.0);
    d->h[0] = -20.0;
    d->h[1] = 15.0;
    d->h[2] = 20.0;
    deck_turn(d, 2.0, 1.0, 0.0, 31, &turn_buf);
}

/* The deck fit of turn_buf from a given 2-D start (res) and turn, no field expected. */
static enum cal_reason refine_calm_turn(const struct cal_plane_turn *turn, struct cal_result *res,
                                        struct cal_deck_info *info)
{
    return cal_plane_deck_refine(&turn_buf.mag, &turn_buf.dip, turn, 0, sqrtf(turn_buf.tilt_sq / (float)turn_buf.n),
                                 turn_buf.tilt_max, 2.0f, 45.0f, res, info);
}

/* A deck that barely tilts (±2° roll, ±1° pitch, 65° of dip) cannot determine hz, and with
 * no field expected and no roll estimate (this turn's path) it is held at 0, whatever the
 * installation has (20 µT here, with 25 µT horizontally). The figure then assumes hz of the horizontal hard iron's size per axis
 * (17.7 µT from the true iron, 16.7 µT as fitted beside the wrong hz; cal_plane_deck.h): the
 * assumed part is that size times hz's heading effect
 * from the covariance. Re-solving with the held value moved by 1 µT measures the effect
 * independently, here along this turn's path (no roll estimate of hz, so F follows the
 * held value; the firmware starts from the roll's hz): within 20 %. The error at the
 * turn's own tilt is the re-solved response times the true hz, and the figure with the
 * assumed part bounds it, which the measured part alone does not. */
static void held_hz_is_in_the_assumed_part(void **state)
{
    (void)state;
    struct synth_distortion d;
    calm_turn(&d);
    struct cal_result res, moved;
    struct cal_deck_info info, info_moved;
    assert_int_equal(solve_turn(&turn_buf, &res, &info), CAL_OK);
    assert_int_equal(info.used, 1);
    assert_int_equal(info.hz_source, CAL_DECK_HZ_ZERO);
    assert_true(fabsf(res.hard_iron_ut.z) < 0.1f);   /* held at 0 (by a stiff prior) */
    const float assumed_ut = cal_deck_hz_assumed_ut(res.hard_iron_ut);
    const vec3f_t h_carrier_ut = res.hard_iron_ut;
    assert_float_equal(assumed_ut, sqrtf(0.5f * (h_carrier_ut.x * h_carrier_ut.x + h_carrier_ut.y * h_carrier_ut.y)),
                       1e-4f);
    assert_true(fabsf(assumed_ut - 17.7f) < 2.0f);   /* √((20² + 15²)/2), as fitted beside a wrong hz */
    assert_float_equal(cal_deck_hz_assumed_ut(vec3f(1.0f, -2.0f, 30.0f)), CAL_DECK_HZ_ASSUMED_MIN_UT, 0.0f);
    assert_float_equal(cal_deck_hz_assumed_ut(vec3f(NAN, 0.0f, 0.0f)), CAL_DECK_HZ_ASSUMED_MIN_UT, 0.0f);
    /* The held value comes from the 2-D start's hz (io); moved by 1 µT. */
    struct cal_plane_turn turn;
    assert_int_equal(solve_start(&turn_buf, &turn, &moved), CAL_OK);
    moved.hard_iron_ut.z += 1.0f;
    assert_int_equal(refine_calm_turn(&turn, &moved, &info_moved), CAL_OK);
    assert_int_equal(info_moved.rotation_fitted, info.rotation_fitted);
    assert_int_equal(info_moved.couplings_fitted, info.couplings_fitted);
    assert_float_equal(moved.hard_iron_ut.z, res.hard_iron_ut.z + 1.0f, 0.05f);
    const double tilt = turn_buf.tilt_max;
    const double per_ut = max_heading_difference_deg(&d, &res.params, &moved.params, tilt);
    const double err = max_error_deg(&d, &res.params, tilt);
    const float measured_part = cal_plane_predict_max_deg(info.heading_sigma_deg, &res.params.a, 0.0f,
                                                          info.rotation_fitted, 1);
    const float reported = hypotf(measured_part, info.hz_assumed_deg);
    printf("deck ±2/±1, dip 65, hz 20 held at 0: error %.3f within %.2f deg; assumed hz %.2f uT, "
           "allowance %.3f deg (re-solved %.3f deg per uT: %.3f); measured part %.3f, figure %.3f\n",
           err, tilt, (double)assumed_ut, (double)info.hz_assumed_deg, per_ut, per_ut * assumed_ut,
           (double)measured_part, (double)reported);
    assert_true(info.hz_assumed_deg > 0.0f);
    assert_true(fabs(info.hz_assumed_deg - per_ut * assumed_ut) <= 0.2 * per_ut * assumed_ut);
    assert_true(fabs(err - per_ut * 20.0) <= 0.25 * per_ut * 20.0);   /* the error is the held hz's */
    assert_true(err > 1.5 * measured_part + 0.02);
    assert_true(0.5 * reported - 0.02 <= err && err <= 1.5 * reported + 0.02);
    deck_dip_deg = 45.6;
    deck_noise_ut = 0.03;
}

/* The same turn when the roll gave an estimate of hz (here 3 µT off the true 20 µT): with no
 * field expected the estimate is the held value (TERMS ROLL), not 0. The error shrinks
 * with the held value's error, the figure still carries the assumed part, and it bounds
 * the error. */
static void held_hz_at_the_roll_estimate(void **state)
{
    (void)state;
    struct synth_distortion d;
    calm_turn(&d);
    struct cal_result at_zero, at_roll;
    struct cal_deck_info info_zero, info_roll;
    assert_int_equal(solve_turn(&turn_buf, &at_zero, &info_zero), CAL_OK);
    assert_int_equal(info_zero.hz_source, CAL_DECK_HZ_ZERO);   /* no estimate: 0 */
    struct cal_plane_turn turn;
    assert_int_equal(solve_start(&turn_buf, &turn, &at_roll), CAL_OK);
    turn.hz_roll_ut = 23.0f;
    assert_int_equal(refine_calm_turn(&turn, &at_roll, &info_roll), CAL_OK);
    assert_int_equal(info_roll.hz_source, CAL_DECK_HZ_ROLL);
    assert_float_equal(at_roll.hard_iron_ut.z, 23.0f, 0.1f);   /* held there */
    const double tilt = turn_buf.tilt_max;
    const double err_zero = max_error_deg(&d, &at_zero.params, tilt);
    const double err_roll = max_error_deg(&d, &at_roll.params, tilt);
    const float reported = hypotf(cal_plane_predict_max_deg(info_roll.heading_sigma_deg, &at_roll.params.a, 0.0f,
                                                            info_roll.rotation_fitted, 1),
                                  info_roll.hz_assumed_deg);
    printf("deck ±2/±1, dip 65, hz 20: held at 0 error %.3f, at the roll's 23 error %.3f (figure %.3f, "
           "assumed %.3f)\n", err_zero, err_roll, (double)reported, (double)info_roll.hz_assumed_deg);
    assert_true(err_roll < 0.5 * err_zero);
    assert_true(info_roll.hz_assumed_deg > 0.0f);
    assert_true(err_roll <= 1.5 * reported + 0.02);
    deck_dip_deg = 45.6;
    deck_noise_ut = 0.03;
}

static void mat_inverse3(const double a[3][3], double inv[3][3]);

/* The deck work after its START stage (the 2-D solution of t, no field expected, the roll's
 * hz as given). */
static void deck_started(const struct turn *t, float hz_roll_ut, struct cal_plane_deck_work *w, struct cal_result *res,
                         struct cal_deck_info *info)
{
    struct cal_plane_turn turn;
    assert_int_equal(solve_start(t, &turn, res), CAL_OK);
    turn.hz_roll_ut = hz_roll_ut;
    assert_int_equal(cal_plane_deck_begin(w, &t->mag, &t->dip, &turn, 0, sqrtf(t->tilt_sq / (float)t->n), t->tilt_max,
                                          2.0f, 45.0f, res, info),
                     CAL_OK);
    assert_int_equal(w->phase, CAL_DECK_PHASE_START);
    assert_int_equal(cal_plane_deck_iterate(w), 1);
}

/* Stages of a work from where it is to its end (iterate, predict). */
static int stages_to_end(struct cal_plane_deck_work *w)
{
    int n = 0;
    while (cal_plane_deck_iterate(w)) {
        n++;
    }
    if (cal_plane_deck_finish(w) != CAL_OK) {
        return -1;
    }
    while (cal_plane_deck_predict_begin(w)) {
        n++;
    }
    while (cal_plane_deck_predict(w, CAL_DECK_PREDICT_ATTITUDES)) {
        n++;
    }
    return (cal_plane_deck_end(w) == CAL_OK) ? n : -1;
}

/* The start's vertical row from the dip rows: on a ±10/±6 turn with a vertical soft iron far
 * from 1 (0.87) and hz far from the roll's value (20 µT against 5 µT), the 4-term solve puts
 * W33 and hz near the truth before any Gauss–Newton fold, with F consistent with them, and
 * the fit then takes fewer stages to the same solution than from the roll's hz and W33 = 1
 * (cal_plane_deck.c dip_rows_start). A calm turn (±2°), which the dip rows do not pin
 * down, keeps the default start. */
static void dip_rows_start_near_the_truth(void **state)
{
    (void)state;
    struct synth_distortion d;
    deck_distortion(&d, 0.0);
    d.h[2] = 20.0;
    d.w[2][2] = d.a[2][2] = 0.87;   /* W (the correction) of the vertical axis; s = W⁻¹ */
    mat_inverse3(d.a, d.s);
    deck_turn(&d, 10.0, 6.0, 0.0, 41, &turn_buf);
    static struct cal_plane_deck_work w;
    struct cal_result res;
    struct cal_deck_info info;
    deck_started(&turn_buf, 5.0f, &w, &res, &info);
    assert_int_equal(w.dip_start, 1);
    const float s = w.p.s;
    const float hz_start_ut = w.t[11] * s;
    /* W is fixed only up to the scale F sets: compare W33 with the horizontal block's. */
    const float w33_rel = w.t[8] / sqrtf(w.t[0] * w.t[3] - w.t[1] * w.t[2]);
    const double w33_rel_true = d.w[2][2] / sqrt(d.w[0][0] * d.w[1][1] - d.w[0][1] * d.w[1][0]);
    printf("dip-rows start: hz %.3f uT (true 20, roll 5), W33/|W_h|^(1/2) %.4f (true %.4f), F %.3f (default %.3f)\n",
           (double)hz_start_ut, (double)w33_rel, w33_rel_true, (double)w.p.field_ut, (double)w.field_start_ut);
    assert_true(fabsf(hz_start_ut - 20.0f) < 1.0f);
    assert_true(fabs(w33_rel - w33_rel_true) < 0.01);
    /* F from the same vertical the default start computes, with W33 and hz from the rows. */
    const float vz = w.t[8] * (w.turn.mean_vert_ut - vec3f_dot(w.turn.mean_down_carrier,
                                                               vec3f(w.t[9] * s, w.t[10] * s, hz_start_ut)));
    assert_float_equal(w.p.field_ut, sqrtf(w.horiz0 * w.horiz0 + vz * vz), 1e-3f);
    const int stages_dip = stages_to_end(&w);
    assert_true(stages_dip > 0);
    assert_float_equal(res.hard_iron_ut.z, 20.0f, 0.3f);
    assert_true(max_error_deg(&d, &res.params, 10.0) < 0.15);
    /* The same turn from the default start (the 4-term solve's W33 and hz replaced): the
     * same solution, more stages. */
    struct cal_result res_default;
    struct cal_deck_info info_default;
    deck_started(&turn_buf, 5.0f, &w, &res_default, &info_default);
    w.dip_start = 0;
    w.t[6] = w.t[7] = 0.0f;
    w.t[8] = 1.0f;
    w.t[11] = 5.0f / s;
    w.p.field_ut = w.field_start_ut;
    const int stages_default = stages_to_end(&w);
    printf("stages to the end: dip-rows start %d, default start %d\n", stages_dip, stages_default);
    assert_true(stages_default > stages_dip);
    assert_float_equal(res_default.hard_iron_ut.z, res.hard_iron_ut.z, 0.05f);
    /* A calm turn: the rows do not determine W33 and hz, the default start stays. */
    calm_turn(&d);
    deck_started(&turn_buf, 23.0f, &w, &res, &info);
    assert_int_equal(w.dip_start, 0);
    assert_float_equal(w.t[8], 1.0f, 0.0f);
    assert_float_equal(w.t[11] * w.p.s, 23.0f, 1e-3f);
    assert_float_equal(w.p.field_ut, w.field_start_ut, 0.0f);
    deck_dip_deg = 45.6;
    deck_noise_ut = 0.03;
}

/* The correction's guard, on constructed solutions: a small correction that keeps W
 * positive definite passes; one that did not converge, a large one (W or h), one whose W
 * turns an axis over, and one with invalid parameters are refused. */
static void debias_guard_refuses_bad_corrections(void **state)
{
    (void)state;
    const mat3f_t w0 = {{{1.05f, 0.02f, -0.01f}, {0.02f, 0.96f, 0.01f}, {-0.01f, 0.01f, 0.97f}}};
    const vec3f_t h0 = vec3f(-7.4f, -1.5f, 1.0f);
    const float field = 49.8f;
    mat3f_t w1 = w0;
    w1.m[2][2] = 1.03f;   /* +6 % on the vertical scale, hz + 5 µT: the 70° case's size */
    const vec3f_t h1 = vec3f(-7.6f, -1.2f, 6.0f);
    assert_int_equal(cal_plane_deck_debias_ok(&w0, h0, &w1, h1, field, 1), 1);
    assert_int_equal(cal_plane_deck_debias_ok(&w0, h0, &w1, h1, field, 0), 0);
    /* |ΔW| = 0.6 against |W| ≈ 1.7: over a quarter. */
    mat3f_t big = w0;
    big.m[2][2] = 1.57f;
    assert_int_equal(cal_plane_deck_debias_ok(&w0, h0, &big, h0, field, 1), 0);
    /* 15 µT of hard iron moved against 49.8 µT of field. */
    assert_int_equal(cal_plane_deck_debias_ok(&w0, h0, &w0, vec3f(-7.4f, -1.5f, 16.0f), field, 1), 0);
    /* A small change that turns an axis over: the iron turned 89° about the vertical is
     * still positive definite in its symmetric part (cos 89° > 0), 91° is not, with det 1
     * and a change of 0.05 either way; 88° passes. */
    const float c89 = cosf(89.0f * 3.14159265f / 180.0f), s89 = sinf(89.0f * 3.14159265f / 180.0f);
    const float c91 = cosf(91.0f * 3.14159265f / 180.0f), s91 = sinf(91.0f * 3.14159265f / 180.0f);
    const float c88 = cosf(88.0f * 3.14159265f / 180.0f), s88 = sinf(88.0f * 3.14159265f / 180.0f);
    const mat3f_t r89 = {{{c89, -s89, 0.0f}, {s89, c89, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    const mat3f_t r91 = {{{c91, -s91, 0.0f}, {s91, c91, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    const mat3f_t r88 = {{{c88, -s88, 0.0f}, {s88, c88, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    assert_int_equal(cal_plane_deck_debias_ok(&r89, h0, &r88, h0, field, 1), 1);
    assert_int_equal(cal_plane_deck_debias_ok(&r89, h0, &r91, h0, field, 1), 0);
    /* det(W) below the valid range (onsite_params_valid: 0.2): refused even when small. */
    const mat3f_t small_det = {{{0.59f, 0.0f, 0.0f}, {0.0f, 0.59f, 0.0f}, {0.0f, 0.0f, 0.59f}}};   /* det 0.205 */
    mat3f_t smaller = small_det;
    smaller.m[0][0] = smaller.m[1][1] = smaller.m[2][2] = 0.58f;   /* det 0.195 */
    assert_int_equal(cal_plane_deck_debias_ok(&small_det, h0, &small_det, h0, field, 1), 1);
    assert_int_equal(cal_plane_deck_debias_ok(&small_det, h0, &smaller, h0, field, 1), 0);
    /* Non-finite corrections never pass. */
    mat3f_t nan_w = w0;
    nan_w.m[0][1] = NAN;
    assert_int_equal(cal_plane_deck_debias_ok(&w0, h0, &nan_w, h0, field, 1), 0);
}

/* A small deterministic generator for the property test below (uniform in [-1, 1)). */
static double unit_rand(unsigned long long *state)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11) / 4503599627370496.0 - 1.0;   /* 2^52 */
}

/* k = W·(c − h) of θ (units: h = s·θ_h, µT) for a point c. */
static void theta_k(const float *t, float s, const double c[3], double k[3])
{
    const double w[3][3] = {{t[0], t[1], t[4]}, {t[2], t[3], t[5]}, {t[6], t[7], t[8]}};
    const double d[3] = {c[0] - s * t[9], c[1] - s * t[10], c[2] - s * t[11]};
    for (int i = 0; i < 3; i++) {
        k[i] = w[i][0] * d[0] + w[i][1] * d[1] + w[i][2] * d[2];
    }
}

/* Largest deviation of k(½) and k(¼) from the straight line between k(0) and k(1), over two
 * points c, relative to |k(1) − k(0)|. */
static double k_nonlinearity(const float *t0, const float *tl[3], float s)
{
    static const double cs[2][3] = {{12.0, -30.0, 41.0}, {-25.0, 8.0, -36.0}};
    static const double lam[3] = {0.25, 0.5, 1.0};
    double worst = 0.0;
    for (int n = 0; n < 2; n++) {
        double k0[3], k[3][3];
        theta_k(t0, s, cs[n], k0);
        for (int j = 0; j < 3; j++) {
            theta_k(tl[j], s, cs[n], k[j]);
        }
        double span = 0.0, dev = 0.0;
        for (int i = 0; i < 3; i++) {
            span += (k[2][i] - k0[i]) * (k[2][i] - k0[i]);
            for (int j = 0; j < 2; j++) {
                dev = fmax(dev, fabs(k[j][i] - (k0[i] + lam[j] * (k[2][i] - k0[i]))));
            }
        }
        worst = fmax(worst, dev / sqrt(span));
    }
    return worst;
}

/* The runs' step (cal_plane_deck_step_apply) moves W by δW and h so that W·(c − h) moves on
 * a straight line for every c: the dip block, linear in W and W·(c − h), is then linear
 * along the step. Random θ and steps of up to 20 % of W and 1/2 of the scale in h: k(¼) and
 * k(½) lie on the line through k(0) and k(1) to float rounding; the straight step t + λδ
 * is off the line by ~0.3 % of the move and more. */
static void step_moves_the_dip_block_linearly(void **state)
{
    (void)state;
    struct cal_plane_deck_problem p;
    memset(&p, 0, sizeof p);
    p.s = 40.0f;
    p.along_path = 1;
    unsigned long long rng = 7;
    double worst_apply = 0.0, least_straight = 1.0;
    for (int trial = 0; trial < 200; trial++) {
        float t[CAL_DECK_PARAMS], d[CAL_DECK_PARAMS];
        for (int k = 0; k < CAL_DECK_PARAMS; k++) {
            const int diag = (k == 0 || k == 3 || k == 8);
            const double r = unit_rand(&rng);
            t[k] = (float)((k >= 9) ? 0.5 * r : (diag ? 1.0 + 0.2 * r : 0.1 * r));
            d[k] = (float)((k >= 9) ? 0.5 * unit_rand(&rng) : 0.2 * unit_rand(&rng));
        }
        static const float lam[3] = {0.25f, 0.5f, 1.0f};
        float applied[3][CAL_DECK_PARAMS], straight[3][CAL_DECK_PARAMS];
        const float *ta[3], *ts[3];
        for (int j = 0; j < 3; j++) {
            float dl[CAL_DECK_PARAMS];
            for (int k = 0; k < CAL_DECK_PARAMS; k++) {
                dl[k] = lam[j] * d[k];
                straight[j][k] = t[k] + dl[k];
            }
            cal_plane_deck_step_apply(&p, t, dl, applied[j]);
            for (int k = 0; k < 9; k++) {
                assert_float_equal(applied[j][k], straight[j][k], 0.0f);   /* W moves by δW */
            }
            ta[j] = applied[j];
            ts[j] = straight[j];
        }
        worst_apply = fmax(worst_apply, k_nonlinearity(t, ta, p.s));
        least_straight = fmin(least_straight, k_nonlinearity(t, ts, p.s));
    }
    printf("off the line (share of the move): the runs' step %.2g worst, the straight step %.2g least\n",
           worst_apply, least_straight);
    assert_true(worst_apply < 2e-5);
    assert_true(least_straight > 3e-3);
    /* The straight step when an h term is held (its prior row is linear in θ), on a turn
     * that does not take the path, and when the stepped W is singular. */
    float t[CAL_DECK_PARAMS] = {1.0f, 0.02f, 0.02f, 0.95f, 0.01f, -0.01f, 0.02f, 0.01f, 0.9f, 0.2f, -0.1f, 0.3f};
    float d[CAL_DECK_PARAMS] = {0.05f, 0.0f, 0.0f, -0.03f, 0.0f, 0.0f, 0.0f, 0.0f, -0.1f, 0.05f, 0.02f, -0.04f};
    float out[CAL_DECK_PARAMS];
    cal_plane_deck_step_apply(&p, t, d, out);
    assert_true(fabsf(out[11] - (t[11] + d[11])) > 1e-3f);   /* the path moves hz otherwise */
    p.prior_w[11] = 1e4f;
    cal_plane_deck_step_apply(&p, t, d, out);
    for (int k = 0; k < CAL_DECK_PARAMS; k++) {
        assert_float_equal(out[k], t[k] + d[k], 0.0f);
    }
    p.prior_w[11] = 0.0f;
    p.along_path = 0;   /* a calm turn's */
    cal_plane_deck_step_apply(&p, t, d, out);
    for (int k = 0; k < CAL_DECK_PARAMS; k++) {
        assert_float_equal(out[k], t[k] + d[k], 0.0f);
    }
    p.along_path = 1;
    d[8] = -t[8];   /* W33 → 0 with W31 = W32 = 0: W₁ singular */
    t[6] = t[7] = 0.0f;
    cal_plane_deck_step_apply(&p, t, d, out);
    for (int k = 0; k < CAL_DECK_PARAMS; k++) {
        assert_float_equal(out[k], t[k] + d[k], 0.0f);
    }
}

/* How the runs step: a calm turn (±2°/±1°, under CAL_DECK_PATH_MIN_TILT_DEG) steps
 * straight; a ±10°/±6° turn along the path. */
static void calm_turn_steps_straight(void **state)
{
    (void)state;
    struct synth_distortion d;
    calm_turn(&d);
    static struct cal_plane_deck_work w;
    struct cal_result res;
    struct cal_deck_info info;
    deck_started(&turn_buf, 23.0f, &w, &res, &info);
    while (w.phase == CAL_DECK_PHASE_FIRST_RUN || w.phase == CAL_DECK_PHASE_HOLD) {
        assert_int_equal(cal_plane_deck_iterate(&w), 1);
    }
    assert_int_equal(w.p.along_path, 0);
    assert_true(stages_to_end(&w) > 0);
    deck_dip_deg = 45.6;
    deck_noise_ut = 0.03;
    /* A rolling deck takes the path. */
    deck_distortion(&d, 0.0);
    deck_turn(&d, 10.0, 6.0, 0.0, 41, &turn_buf);
    deck_started(&turn_buf, 5.0f, &w, &res, &info);
    assert_int_equal(w.p.along_path, 1);
}

/* A DEBIAS run is ended early only when the guard's refusal is known for a run that
 * goes on contracting (cal_plane_deck_refusal_known): for random corrections near the guard's limit and
 * contractions ρ ≤ 0.6, every θ the rest of a geometric run can reach (each term at most
 * last·ρ/(1 − ρ) away) is refused by cal_plane_deck_debias_ok whenever the refusal was
 * called known; corrections known both ways occur; ρ > ½ is never known. */
static void refusal_known_only_when_contracting(void **state)
{
    (void)state;
    const mat3f_t w0 = {{{0.92f, 0.02f, -0.01f}, {0.02f, 1.04f, 0.01f}, {-0.01f, 0.01f, 0.75f}}};
    const vec3f_t h0 = vec3f(3.0f, -12.0f, -25.0f);
    const float field = 34.4f, s = 40.0f;
    unsigned long long rng = 11;
    int known = 0, unknown_large = 0, checked = 0;
    for (int trial = 0; trial < 4000; trial++) {
        /* A correction of 0–2× the limit in h or W. */
        mat3f_t w1 = w0;
        vec3f_t h1 = h0;
        const double size = 1.0 + unit_rand(&rng);
        if (trial % 2) {
            h1.z += (float)(size * 0.25 * field);
        } else {
            w1.m[2][2] += (float)(size * 0.25 * sqrt(3.0));
        }
        const float prev = 0.05f, rho = (float)(0.3 + 0.3 * unit_rand(&rng));
        const float last = rho * prev;
        const int is_known = cal_plane_deck_refusal_known(&w0, h0, &w1, h1, field, s, last, prev);
        if (rho > 0.5f) {
            assert_int_equal(is_known, 0);
            continue;
        }
        const float rest = last * rho / (1.0f - rho);
        if (!is_known) {
            unknown_large += !cal_plane_deck_debias_ok(&w0, h0, &w1, h1, field, 1);
            continue;
        }
        known++;
        for (int n = 0; n < 50; n++) {
            mat3f_t wr = w1;
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    wr.m[i][j] += (float)(rest * unit_rand(&rng));
                }
            }
            const float hx = h1.x + (float)(s * rest * unit_rand(&rng));
            const float hy = h1.y + (float)(s * rest * unit_rand(&rng));
            const vec3f_t hr = vec3f(hx, hy, h1.z + (float)(s * rest * unit_rand(&rng)));
            assert_int_equal(cal_plane_deck_debias_ok(&w0, h0, &wr, hr, field, 1), 0);
            checked++;
        }
    }
    printf("refusal known %d times (%d reachable corrections checked), refused but not known %d\n", known, checked,
           unknown_large);
    assert_true(known > 500 && unknown_large > 10);
    /* A correction within the limit is never known refused, however fast the run contracts. */
    assert_int_equal(cal_plane_deck_refusal_known(&w0, h0, &w0, vec3f(h0.x, h0.y, h0.z + 5.0f), field, s, 1e-6f,
                                                  0.05f),
                     0);
}

/* The path step on noisy, tilted turns (±10°/±6°, dip 70°, 0.2 µT: the noise bias puts
 * the free solution far from the 2-D start along W33 against hz): the straight step's
 * solutions, in fewer stages (measured 106 against 140 over the six seeds). */
static void path_step_saves_stages(void **state)
{
    (void)state;
    struct synth_distortion d;
    deck_dip_deg = 70.0;
    deck_noise_ut = 0.2;
    deck_distortion(&d, 0.0);
    static struct cal_plane_deck_work w, w_straight;
    int stages_path = 0, stages_straight = 0, turns = 0;
    double worst_dh = 0.0;
    for (unsigned long long seed = 41; seed < 47; seed++) {
        deck_turn(&d, 10.0, 6.0, 0.0, seed, &turn_buf);
        struct cal_result res, res_straight;
        struct cal_deck_info info, info_straight;
        deck_started(&turn_buf, 5.0f, &w, &res, &info);
        deck_started(&turn_buf, 5.0f, &w_straight, &res_straight, &info_straight);
        w_straight.p.along_path = 0;   /* straight */
        const int a = stages_to_end(&w), b = stages_to_end(&w_straight);
        assert_true(a > 0 && b > 0);
        assert_int_equal(w.p.along_path, 1);
        turns++;
        stages_path += a;
        stages_straight += b;
        const vec3f_t dh = vec3f_sub(res.hard_iron_ut, res_straight.hard_iron_ut);
        worst_dh = fmax(worst_dh, sqrt((double)vec3f_dot(dh, dh)));
        const double err = max_error_deg(&d, &res.params, 10.0);
        const double err_straight = max_error_deg(&d, &res_straight.params, 10.0);
        printf("seed %llu: stages %d along the path, %d straight; max error %.3f / %.3f\n", seed, a, b, err,
               err_straight);
        assert_true(fabs(err - err_straight) < 0.01);
    }
    deck_dip_deg = 45.6;
    deck_noise_ut = 0.03;
    printf("%d turns: stages %d along the path, %d straight; hard iron apart %.4f uT at most\n", turns, stages_path,
           stages_straight, worst_dh);
    assert_int_equal(turns, 6);
    assert_true(stages_path * 10 < stages_straight * 9);
    assert_true(worst_dh < 0.05);
}

/* 3×3 inverse by the adjugate (double). */
static void mat_inverse3(const double a[3][3], double inv[3][3])
{
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            inv[i][j] = (a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]) / det;
        }
    }
}

/* The prediction's heading gradient (cal_plane_deck_heading_gradient) against central
 * differences of the double-precision heading (seed eqs. 1-3, synth.c) of W·(m − h), at
 * level and tilted test attitudes, for every one of the 12 parameters. */
static void heading_gradient_matches_differences(void **state)
{
    (void)state;
    struct cal_plane_deck_problem p;
    memset(&p, 0, sizeof p);
    p.s = 50.0f;
    const float theta[CAL_DECK_PARAMS] = {1.05f, 0.03f, 0.01f, 0.96f, -0.02f, 0.03f,
                                          0.02f, -0.01f, 1.02f, 0.2f,  -0.1f,  0.4f};
    /* W by rows from θ's order (W11, W12, W21, W22, W13, W23, W31, W32, W33), h = s·θ_h. */
    const double w[3][3] = {{theta[0], theta[1], theta[4]}, {theta[2], theta[3], theta[5]},
                            {theta[6], theta[7], theta[8]}};
    const double h[3] = {p.s * theta[9], p.s * theta[10], p.s * theta[11]};
    const double att[4][3] = {{0.0, 0.0, 0.0}, {130.0, 0.0, 10.0}, {250.0, 10.0, 0.0}, {40.0, -8.0, 6.0}};
    const double horiz = 21.0, vert = 40.0;
    for (int a = 0; a < 4; a++) {
        double c[3][3], b[3], g[3], winv[3][3];
        synth_euler_to_c(att[a][0], att[a][1], att[a][2], c);
        /* Field (H, 0, V) and gravity (0, 0, 1) in NED, into the carrier: Cᵀ·v. */
        for (int i = 0; i < 3; i++) {
            b[i] = c[0][i] * horiz + c[2][i] * vert;
            g[i] = c[2][i];
        }
        mat_inverse3(w, winv);
        double m[3];
        for (int i = 0; i < 3; i++) {
            m[i] = h[i] + winv[i][0] * b[0] + winv[i][1] * b[1] + winv[i][2] * b[2];
        }
        mat3f_t cf;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                cf.m[i][j] = (float)c[i][j];
            }
        }
        float grad[CAL_DECK_PARAMS];
        cal_plane_deck_heading_gradient(&p, theta, &cf, vec3f((float)m[0], (float)m[1], (float)m[2]),
                                        (float)horiz, grad);
        for (int k = 0; k < CAL_DECK_PARAMS; k++) {
            double hd[2];
            for (int sgn = 0; sgn < 2; sgn++) {
                const double step = sgn ? -1e-6 : 1e-6;
                double t[CAL_DECK_PARAMS];
                for (int n = 0; n < CAL_DECK_PARAMS; n++) {
                    t[n] = theta[n] + ((n == k) ? step : 0.0);
                }
                const double wt[3][3] = {{t[0], t[1], t[4]}, {t[2], t[3], t[5]}, {t[6], t[7], t[8]}};
                const double d[3] = {m[0] - p.s * t[9], m[1] - p.s * t[10], m[2] - p.s * t[11]};
                double bc[3];
                for (int i = 0; i < 3; i++) {
                    bc[i] = wt[i][0] * d[0] + wt[i][1] * d[1] + wt[i][2] * d[2];
                }
                hd[sgn] = synth_heading_deg(g, bc);
            }
            double diff = synth_angle_diff_deg(hd[0], hd[1]) / 2e-6;
            assert_true(fabs(grad[k] - diff) <= 1e-3 * fabs(diff) + 2e-3);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rolling_deck_determines_vertical_terms),
        cmocka_unit_test(gentle_roll_is_enough),
        cmocka_unit_test(level_turn_determines_none),
        cmocka_unit_test(acceleration_refused),
        cmocka_unit_test(too_few_samples),
        cmocka_unit_test(predicted_figure_parts),
        cmocka_unit_test(noise_bias_removed_at_high_dip),
        cmocka_unit_test(debias_guard_refuses_bad_corrections),
        cmocka_unit_test(step_moves_the_dip_block_linearly),
        cmocka_unit_test(refusal_known_only_when_contracting),
        cmocka_unit_test(calm_turn_steps_straight),
        cmocka_unit_test(path_step_saves_stages),
        cmocka_unit_test(refused_correction_keeps_the_plain_solution),
        cmocka_unit_test(debias_converges_under_rounding),
        cmocka_unit_test(heading_gradient_matches_differences),
        cmocka_unit_test(held_hz_is_in_the_assumed_part),
        cmocka_unit_test(held_hz_at_the_roll_estimate),
        cmocka_unit_test(dip_rows_start_near_the_truth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
