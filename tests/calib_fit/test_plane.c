/* PLANE_CIRCLE, PLANE_POINTS and the deviation curve against known distortions. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>

#include "calib/attitude.h"
#include "calib/cal_coverage.h"
#include "calib/cal_deviation.h"
#include "calib/cal_plane.h"
#include "calib/cal_plane_turn.h"
#include "synth.h"

/* A symmetric 3-D soft iron and a hard iron larger than the horizontal field; no rotation
 * (a rotation about the vertical is a pure heading offset a level turn cannot see). */
static void plane_distortion(struct synth_distortion *d, double field, double dip)
{
    synth_identity_distortion(d, field, dip);
    double w[3][3] = {{1.18, 0.09, -0.12}, {0.09, 0.84, 0.07}, {-0.12, 0.07, 1.05}};
    double s[3][3];
    /* s = w⁻¹ via cofactors (symmetric). */
    double det = w[0][0] * (w[1][1] * w[2][2] - w[1][2] * w[2][1]) -
                 w[0][1] * (w[1][0] * w[2][2] - w[1][2] * w[2][0]) +
                 w[0][2] * (w[1][0] * w[2][1] - w[1][1] * w[2][0]);
    s[0][0] = (w[1][1] * w[2][2] - w[1][2] * w[2][1]) / det;
    s[0][1] = (w[0][2] * w[2][1] - w[0][1] * w[2][2]) / det;
    s[0][2] = (w[0][1] * w[1][2] - w[0][2] * w[1][1]) / det;
    s[1][0] = s[0][1];
    s[1][1] = (w[0][0] * w[2][2] - w[0][2] * w[2][0]) / det;
    s[1][2] = (w[0][2] * w[1][0] - w[0][0] * w[1][2]) / det;
    s[2][0] = s[0][2];
    s[2][1] = s[1][2];
    s[2][2] = (w[0][0] * w[1][1] - w[0][1] * w[1][0]) / det;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            d->w[i][j] = d->a[i][j] = w[i][j];
            d->s[i][j] = s[i][j];
        }
    }
    d->h[0] = 31.0;
    d->h[1] = -24.0;
    d->h[2] = 18.0;
}

static void level_sample(const struct synth_distortion *d, double heading, double pitch, double roll,
                         double noise, struct synth_rng *rng, vec3f_t *mag, vec3f_t *acc, double *true_heading)
{
    double c[3][3], b[3], g[3], m[3];
    synth_euler_to_c(heading, pitch, roll, c);
    synth_body(d, c, b, g);
    synth_measure(d, b, noise, rng, m);
    *mag = vec3f((float)m[0], (float)m[1], (float)m[2]);
    *acc = vec3f((float)g[0], (float)g[1], (float)g[2]);
    if (true_heading) {
        *true_heading = synth_heading_deg(g, b);
    }
}

static double level_heading_error(const struct synth_distortion *d, const struct onsite_params *p)
{
    double worst = 0.0;
    for (int k = 0; k < 360; k += 5) {
        vec3f_t mag, acc;
        double truth;
        level_sample(d, k, 0.0, 0.0, 0.0, NULL, &mag, &acc, &truth);
        struct attitude att;
        attitude_compute(acc, onsite_apply(p, mag), &att);
        worst = fmax(worst, fabs(synth_angle_diff_deg(att.heading_deg, truth)));
    }
    return worst;
}

/* A PLANE_CIRCLE turn as the session keeps it (cal_session_plane.c): the tracker (heading
 * bins, largest tilt), the ellipse moments and the turn's sums; no points. */
struct circle_run {
    struct ellipse_acc acc;
    struct cal_circle_tracker tr;
    struct cal_plane_level_acc level;
    unsigned flags;
};

static void circle_run_init(struct circle_run *c)
{
    ellipse_acc_init(&c->acc, 0.0f);
    cal_circle_tracker_init(&c->tr);
    cal_plane_level_acc_init(&c->level);
    c->flags = 0;
}

/* One sample, the session's tilt limit for the tracker (a rolling deck's). */
static void circle_run_add(struct circle_run *c, vec3f_t mag, vec3f_t g)
{
    struct attitude att;
    attitude_compute(g, mag, &att);
    c->flags = cal_circle_tracker_add(&c->tr, att.level_mag.x, att.level_mag.y, att.pitch_deg, att.roll_deg, 15.0f);
    if (!(c->flags & CIRCLE_TILTED) && ellipse_acc_add(&c->acc, att.level_mag.x, att.level_mag.y) == CAL_OK) {
        cal_plane_level_acc_add(&c->level, mag, g);
    }
}

static enum cal_reason circle_run_solve(const struct circle_run *c, const struct cal_plane_options *opt,
                                        struct cal_result *res)
{
    struct cal_plane_turn turn;
    cal_plane_turn_make(&c->tr.bins, &c->level, c->tr.tilt_max_deg, &turn);
    return cal_plane_circle_solve(&c->acc, &turn, opt, res);
}

static void test_plane_circle_recovers_2d(void **state)
{
    (void)state;
    const double fields[3][2] = {{48.0, 60.0}, {25.0, -30.0}, {60.0, 72.0}};
    for (int f = 0; f < 3; f++) {
        struct synth_rng rng;
        synth_seed(&rng, 40 + f);
        struct synth_distortion d;
        plane_distortion(&d, fields[f][0], fields[f][1]);
        static struct circle_run run;
        circle_run_init(&run);
        /* One and a bit turns at 10 Hz, 36°/s, on a deck rocking by 0.3° (the levelled fit
         * sees the vertical hard iron leak in as tilt·hz: the documented limitation). */
        for (int i = 0; i < 110; i++) {
            vec3f_t mag, g;
            level_sample(&d, 100.0 + 3.6 * i, 0.3 * sin(0.3 * i), 0.3 * cos(0.2 * i), 0.05, &rng, &mag, &g, NULL);
            circle_run_add(&run, mag, g);
        }
        printf("tracker: turned %.1f deg, max step %.1f deg, too fast %d, gap %.0f deg\n",
               (double)run.tr.unwrapped_deg, (double)run.tr.max_step_deg, run.tr.too_fast,
               (double)cal_turn_bins_gap_deg(&run.tr.bins));
        assert_true(run.flags & CIRCLE_COMPLETE);
        assert_int_equal(run.tr.too_fast, 0);
        assert_int_equal(run.acc.count, 110);
        struct cal_plane_options opt;
        cal_plane_options_default(&opt);
        struct cal_result res;
        assert_int_equal(circle_run_solve(&run, &opt, &res), CAL_OK);
        assert_float_equal(res.quality.coverage_pct, 100.0f, 0.0f);   /* a full turn */
        assert_true(res.quality.level_only);
        /* 2-D hard iron at level: h_xy plus the constant the x/y-z soft-iron terms give. */
        double bz = d.field_ut * sin(d.dip_deg * 0.017453292519943295);
        double hx = d.h[0] + d.s[0][2] * bz, hy = d.h[1] + d.s[1][2] * bz;
        assert_float_equal(res.hard_iron_ut.x, hx, 0.1);
        assert_float_equal(res.hard_iron_ut.y, hy, 0.1);
        double err = level_heading_error(&d, &res.params);
        printf("plane circle F %.0f dip %.0f: %d pts, level heading error max %.3f deg, cov %.0f %%, pred %.3f\n",
               d.field_ut, d.dip_deg, run.acc.count, err, (double)res.quality.coverage_pct,
               (double)res.quality.heading_error_deg);
        assert_true(err <= 0.3);
        /* Without calibration the same readings are far off. */
        struct onsite_params id;
        onsite_params_identity(&id);
        assert_true(level_heading_error(&d, &id) > 10.0);
    }
}

static void test_plane_circle_tracker(void **state)
{
    (void)state;
    struct cal_circle_tracker tr;
    cal_circle_tracker_init(&tr);
    /* Horizontal field 20 µT about a 35 µT hard iron: the raw heading never turns. */
    unsigned f = 0;
    for (int i = 0; i <= 200; i++) {
        float a = -(float)i * 1.0f * 0.017453292f;   /* clockwise */
        f = cal_circle_tracker_add(&tr, 35.0f + 20.0f * cosf(a), -10.0f + 20.0f * sinf(a), 0.5f, -0.5f, 5.0f);
    }
    assert_false(f & CIRCLE_COMPLETE);
    assert_true(tr.unwrapped_deg > 150.0f && tr.unwrapped_deg < 210.0f);
    for (int i = 201; i <= 380; i++) {
        float a = -(float)i * 1.0f * 0.017453292f;
        f = cal_circle_tracker_add(&tr, 35.0f + 20.0f * cosf(a), -10.0f + 20.0f * sinf(a), 0.5f, -0.5f, 5.0f);
    }
    assert_true(f & CIRCLE_COMPLETE);
    assert_int_equal(tr.too_fast, 0);
    /* Too fast: a turn at 40° per sample. */
    struct cal_circle_tracker fast;
    cal_circle_tracker_init(&fast);
    for (int i = 0; i < 12; i++) {
        float b = -(float)i * 40.0f * 0.017453292f;
        f = cal_circle_tracker_add(&fast, 35.0f + 20.0f * cosf(b), -10.0f + 20.0f * sinf(b), 0.0f, 0.0f, 5.0f);
    }
    assert_true(fast.too_fast > 0);
    assert_true(f & CIRCLE_TOO_FAST);
    /* Tilted: refused and not tracked. */
    float before = tr.unwrapped_deg;
    f = cal_circle_tracker_add(&tr, 0.0f, 0.0f, 7.0f, 0.0f, 5.0f);
    assert_int_equal(f, CIRCLE_TILTED);
    assert_float_equal(tr.unwrapped_deg, before, 0.0f);
}

static void test_plane_refusals(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 8);
    struct synth_distortion d;
    plane_distortion(&d, 48.0, 60.0);
    struct cal_plane_options opt;
    cal_plane_options_default(&opt);
    struct cal_result res;
    /* Half a circle: POOR_COVERAGE. */
    static struct circle_run run;
    circle_run_init(&run);
    for (int i = 0; i < 50; i++) {
        vec3f_t mag, g;
        level_sample(&d, 3.6 * i, 0, 0, 0.05, &rng, &mag, &g, NULL);
        circle_run_add(&run, mag, g);
    }
    assert_int_equal(circle_run_solve(&run, &opt, &res), CAL_FAIL_POOR_COVERAGE);
    /* Tilted by 10°: NOT_LEVEL. */
    circle_run_init(&run);
    for (int i = 0; i < 40; i++) {
        vec3f_t mag, g;
        level_sample(&d, 9.0 * i, 10.0, 0, 0.05, &rng, &mag, &g, NULL);
        circle_run_add(&run, mag, g);
    }
    assert_int_equal(circle_run_solve(&run, &opt, &res), CAL_FAIL_NOT_LEVEL);
    /* Too few. */
    circle_run_init(&run);
    for (int i = 0; i < 4; i++) {
        vec3f_t mag, g;
        level_sample(&d, 90.0 * i, 0, 0, 0.05, &rng, &mag, &g, NULL);
        circle_run_add(&run, mag, g);
    }
    assert_int_equal(circle_run_solve(&run, &opt, &res), CAL_FAIL_TOO_FEW_POINTS);
    assert_int_equal(ellipse_acc_add(&run.acc, NAN, 1.0f), CAL_FAIL_INVALID_INPUT);
    /* Points without references bunched in 90°: POOR_COVERAGE. */
    vec3f_t m[6], g[6];
    for (int i = 0; i < 6; i++) {
        level_sample(&d, 18.0 * i, 0, 0, 0.02, &rng, &m[i], &g[i], NULL);
    }
    enum cal_reason r = cal_plane_points_solve(m, g, 6, &opt, &res);
    assert_true(r == CAL_FAIL_POOR_COVERAGE);
}

static void test_plane_points_no_reference(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 9);
    struct synth_distortion d;
    plane_distortion(&d, 48.0, 60.0);
    struct cal_plane_options opt;
    cal_plane_options_default(&opt);
    struct cal_result res;
    vec3f_t m[8], g[8];
    for (int i = 0; i < 8; i++) {
        level_sample(&d, 45.0 * i + 10.0, 0, 0, 0.02, &rng, &m[i], &g[i], NULL);
    }
    assert_int_equal(cal_plane_points_solve(m, g, 8, &opt, &res), CAL_OK);
    double err = level_heading_error(&d, &res.params);
    printf("plane points (8, no refs): level heading error max %.3f deg\n", err);
    assert_true(err <= 0.3);
    /* Four points, pure hard iron: the circle fit recovers it. */
    struct synth_distortion dh;
    synth_identity_distortion(&dh, 48.0, 60.0);
    dh.h[0] = 12.0;
    dh.h[1] = -7.0;
    for (int i = 0; i < 4; i++) {
        level_sample(&dh, 90.0 * i + 30.0, 0, 0, 0.0, NULL, &m[i], &g[i], NULL);
    }
    assert_int_equal(cal_plane_points_solve(m, g, 4, &opt, &res), CAL_OK);
    assert_float_equal(res.hard_iron_ut.x, 12.0f, 1e-3f);
    assert_float_equal(res.hard_iron_ut.y, -7.0f, 1e-3f);
    assert_true(level_heading_error(&dh, &res.params) < 0.01);
}

static void test_deviation_exact(void **state)
{
    (void)state;
    const struct deviation_params truth = {1.5f, -4.0f, 2.5f, 0.8f, -1.2f, 1};
    float meas[12], ref[12];
    for (int i = 0; i < 12; i++) {
        meas[i] = 30.0f * (float)i + 7.0f;
        ref[i] = angle_wrap_360(meas[i] - cal_deviation_at(&truth, meas[i]));
    }
    struct deviation_params p;
    float rms;
    assert_int_equal(cal_deviation_fit(meas, ref, 12, &p, &rms), CAL_OK);
    assert_true(p.valid);
    assert_float_equal(p.a, truth.a, 1e-3f);
    assert_float_equal(p.b, truth.b, 1e-3f);
    assert_float_equal(p.c, truth.c, 1e-3f);
    assert_float_equal(p.d, truth.d, 1e-3f);
    assert_float_equal(p.e, truth.e, 1e-3f);
    assert_true(rms < 1e-3f);
    /* Applying it returns the reference heading, across the 0/360 wrap too. */
    for (int i = 0; i < 12; i++) {
        assert_float_equal(synth_angle_diff_deg(cal_deviation_apply(&p, meas[i]), ref[i]), 0.0, 1e-3);
    }
    /* Exactly five points: still exact. */
    float m5[5], r5[5];
    const int pick[5] = {0, 2, 5, 7, 10};   /* 7, 67, 157, 217, 307 deg */
    for (int i = 0; i < 5; i++) {
        m5[i] = meas[pick[i]];
        r5[i] = ref[pick[i]];
    }
    assert_int_equal(cal_deviation_fit(m5, r5, 5, &p, NULL), CAL_OK);
    assert_float_equal(p.d, truth.d, 2e-3f);
    assert_float_equal(p.e, truth.e, 2e-3f);
    /* ... but five points within 120 deg cannot separate the harmonics. */
    assert_int_equal(cal_deviation_fit(meas, ref, 5, &p, NULL), CAL_FAIL_POOR_COVERAGE);
    /* Four cardinal points: A, B, C, E with D = 0. */
    const struct deviation_params t4 = {-2.0f, 3.0f, 1.0f, 0.0f, 0.7f, 1};
    float m4[4] = {0.0f, 90.0f, 180.0f, 270.0f}, r4[4];
    for (int i = 0; i < 4; i++) {
        r4[i] = angle_wrap_360(m4[i] - cal_deviation_at(&t4, m4[i]));
    }
    assert_int_equal(cal_deviation_fit(m4, r4, 4, &p, NULL), CAL_OK);
    assert_float_equal(p.a, t4.a, 1e-3f);
    assert_float_equal(p.b, t4.b, 1e-3f);
    assert_float_equal(p.c, t4.c, 1e-3f);
    assert_float_equal(p.d, 0.0f, 0.0f);
    assert_float_equal(p.e, t4.e, 1e-3f);
    /* Refusals. */
    assert_int_equal(cal_deviation_fit(m4, r4, 3, &p, NULL), CAL_FAIL_TOO_FEW_POINTS);
    assert_false(p.valid);
    float bunch[6] = {10, 12, 14, 16, 18, 20};
    assert_int_equal(cal_deviation_fit(bunch, bunch, 6, &p, NULL), CAL_FAIL_POOR_COVERAGE);
    float cardinal5[5] = {0, 90, 180, 270, 0};   /* sin 2h = 0 at all: D unobservable */
    assert_int_equal(cal_deviation_fit(cardinal5, cardinal5, 5, &p, NULL), CAL_FAIL_POOR_COVERAGE);
    float bad[5] = {0, 90, NAN, 270, 45};
    assert_int_equal(cal_deviation_fit(bad, cardinal5, 5, &p, NULL), CAL_FAIL_INVALID_INPUT);
    /* Invalid params are the identity. */
    assert_float_equal(cal_deviation_apply(&p, 123.0f), 123.0f, 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plane_circle_recovers_2d),
        cmocka_unit_test(test_plane_circle_tracker),
        cmocka_unit_test(test_plane_refusals),
        cmocka_unit_test(test_plane_points_no_reference),
        cmocka_unit_test(test_deviation_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
