/* Space calibration (SPACE_POINTS / SPACE_ROTATION) against known synthetic distortions,
 * and every refusal reason on inputs built to trigger it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "calib/cal_rotation.h"
#include "space_case.h"

static double rad_deg(double r) { return r * 57.29577951308232; }

/* Angle (deg) of R_est·R_trueᵀ. */
static double rotation_diff_deg(const mat3f_t *est, const double tru[3][3])
{
    double tr = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 3; k++) {
            tr += est->m[i][k] * tru[i][k];
        }
    }
    double c = fmin(1.0, fmax(-1.0, 0.5 * (tr - 1.0)));
    return rad_deg(acos(c));
}

/* 12 well-spread points, 20 nT noise, the distortion ranges: parameters and
 * headings against the truth. */
static void test_space_truth_12_points(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 12);
    struct synth_ranges rg;
    synth_default_ranges(&rg);
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    double worst_h = 0, worst_w = 0, worst_rot = 0, worst_level = 0, worst_tilt = 0;
    double worst_norm = 0, sum_level2 = 0, sum_tilt2 = 0, worst_pred_ratio = 0; /* sum pred^2 */
    static struct space_case sc;
    const int cases = 300;
    for (int k = 0; k < cases; k++) {
        synth_random_distortion(&rng, &rg, &sc.d);
        sc.d.noise_ut = 0.020;
        space_case_icosa(&sc, &rng, 0.0003, 1);
        opt.expected_field_ut = (float)sc.d.field_ut;
        struct cal_result res;
        enum cal_reason r = cal_space_solve(&sc.acc, sc.buf.mag_ut, sc.buf.acc_g, sc.buf.n, &opt, &res);
        if (r != CAL_OK) {
            printf("case %d failed: %s\n", k, cal_reason_name(r));
        }
        assert_int_equal(r, CAL_OK);
        assert_true(res.quality.rotation_observed);
        double dh = 0, dw = 0;
        const float *hv = &res.hard_iron_ut.x;
        for (int i = 0; i < 3; i++) {
            dh = fmax(dh, fabs(hv[i] - sc.d.h[i]));
            for (int j = 0; j < 3; j++) {
                dw = fmax(dw, fabs(res.soft_w.m[i][j] - sc.d.w[i][j]));
            }
        }
        struct heading_errors he;
        heading_error_grid_params(&sc.d, &res.params, &he);
        double horiz = sc.d.field_ut * cos(sc.d.dip_deg * 0.017453292519943295);
        double noise_deg = rad_deg(sc.d.noise_ut / horiz);   /* one reading's heading noise */
        worst_h = fmax(worst_h, dh);
        worst_w = fmax(worst_w, dw);
        worst_rot = fmax(worst_rot, rotation_diff_deg(&res.rotation, sc.d.r));
        worst_level = fmax(worst_level, he.level_max_deg);
        worst_tilt = fmax(worst_tilt, he.tilt_max_deg);
        worst_norm = fmax(worst_norm, he.tilt_max_deg / noise_deg);
        sum_level2 += he.level_rms_deg * he.level_rms_deg;
        sum_tilt2 += he.tilt_rms_deg * he.tilt_rms_deg;
        worst_pred_ratio += (double)res.quality.heading_error_deg * res.quality.heading_error_deg;
    }
    double level_rms = sqrt(sum_level2 / cases), tilt_rms = sqrt(sum_tilt2 / cases);
    /* With 12 points one case's residual has 3 degrees of freedom, so the prediction is
     * judged on the ensemble: its RMS against the actual RMS. */
    double pred_ratio = sqrt(worst_pred_ratio / cases) / tilt_rms;
    printf("truth, %d cases, 12 points, 20 nT, 0.3 mg: worst |dh| %.4f uT, |dW| %.5f, rot %.4f deg\n",
           cases, worst_h, worst_w, worst_rot);
    printf("  heading error RMS over cases+grid: level %.4f deg, pitch/roll<=60 %.4f deg\n",
           level_rms, tilt_rms);
    printf("  worst single attitude: level %.4f deg, tilt %.4f deg (= %.2f x sigma/H); "
           "predicted/actual RMS %.2f\n", worst_level, worst_tilt, worst_norm, pred_ratio);
    assert_true(worst_h < 0.1);
    assert_true(worst_w < 0.01);
    assert_true(worst_rot < 0.3);
    /* MCL601 class (seed table 1): <= 0.1 deg RMS level, <= 0.2 deg RMS tilted. */
    assert_true(level_rms <= 0.1);
    assert_true(tilt_rms <= 0.2);
    /* Worst case bounded by the noise physics: a few times one reading's sigma/H. */
    assert_true(worst_norm < 8.0);
    assert_true(pred_ratio > 0.5 && pred_ratio < 2.0);
}

/* Noise-free data: exact recovery (float resolution), with and without expected field. */
static void test_space_noise_free_exact(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 99);
    struct synth_ranges rg;
    synth_default_ranges(&rg);
    static struct space_case sc;
    for (int k = 0; k < 50; k++) {
        synth_random_distortion(&rng, &rg, &sc.d);
        sc.d.noise_ut = 0.0;
        space_case_icosa(&sc, &rng, 0.0, k & 1);
        struct cal_space_options opt;
        cal_space_options_default(&opt);
        opt.expected_field_ut = (k & 1) ? (float)sc.d.field_ut : 0.0f;
        struct cal_result res;
        assert_int_equal(cal_space_solve(&sc.acc, sc.buf.mag_ut, sc.buf.acc_g, sc.buf.n, &opt, &res), CAL_OK);
        const float *hv = &res.hard_iron_ut.x;
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(hv[i] - sc.d.h[i]) < 2e-3 * sc.d.field_ut);
        }
        struct heading_errors he;
        heading_error_grid_params(&sc.d, &res.params, &he);
        assert_true(he.tilt_max_deg < 0.02);
        assert_true(res.quality.residual_pct < 0.01f);
        if (k & 1) {
            assert_float_equal(res.quality.field_ut, sc.d.field_ut, 1e-3 * sc.d.field_ut);
        }
    }
}

/* Hard iron as large as the field: the ellipsoid passes through the sensor origin. */
static void test_space_ellipsoid_through_origin(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 7);
    static struct space_case sc;
    synth_identity_distortion(&sc.d, 48.0, 60.0);
    sc.d.h[0] = 30.0;
    sc.d.h[1] = -30.0;
    sc.d.h[2] = 24.0;   /* |h| = 48.8 µT > F */
    sc.d.noise_ut = 0.02;
    space_case_icosa(&sc, &rng, 0.0003, 0);
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    struct cal_result res;
    assert_int_equal(cal_space_solve(&sc.acc, sc.buf.mag_ut, sc.buf.acc_g, sc.buf.n, &opt, &res), CAL_OK);
    assert_float_equal(res.hard_iron_ut.x, 30.0, 0.05);
    assert_float_equal(res.hard_iron_ut.y, -30.0, 0.05);
    assert_float_equal(res.hard_iron_ut.z, 24.0, 0.05);
    struct heading_errors he;
    heading_error_grid_params(&sc.d, &res.params, &he);
    assert_true(he.tilt_max_deg < 0.2);
}

/* Continuous rotation: many samples, bounded decimated buffer, same accuracy. */
static void test_space_rotation_decimated(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 3);
    struct synth_ranges rg;
    synth_default_ranges(&rg);
    struct synth_distortion d;
    synth_random_distortion(&rng, &rg, &d);
    d.noise_ut = 0.05;
    d.dip_deg = 55.0;
    struct ellipsoid_acc acc;
    struct cal_point_buffer buf;
    ellipsoid_acc_init(&acc, 0.0f);
    cal_point_buffer_init(&buf);
    /* Tumble: heading turns fast, pitch and roll swing slowly, 3000 samples. */
    for (int i = 0; i < 3000; i++) {
        double t = i / 3000.0;
        double c[3][3], b[3], g[3], m[3];
        synth_euler_to_c(360.0 * 6.0 * t, 80.0 * sin(2.0 * 3.14159265 * 2.3 * t),
                         175.0 * sin(2.0 * 3.14159265 * 0.7 * t + 0.5), c);
        synth_body(&d, c, b, g);
        synth_measure(&d, b, d.noise_ut, &rng, m);
        vec3f_t mf = vec3f((float)m[0], (float)m[1], (float)m[2]);
        vec3f_t gf = vec3f((float)(g[0] + 0.003 * synth_gauss(&rng)), (float)(g[1] + 0.003 * synth_gauss(&rng)),
                           (float)(g[2] + 0.003 * synth_gauss(&rng)));
        assert_int_equal(ellipsoid_acc_add(&acc, mf), CAL_OK);
        assert_true(cal_point_buffer_offer(&buf, mf, gf, 0.1f * (float)d.field_ut) >= 0);
    }
    assert_int_equal(buf.n, CAL_POINT_BUFFER_MAX);
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    struct cal_result res;
    assert_int_equal(cal_space_solve(&acc, buf.mag_ut, buf.acc_g, buf.n, &opt, &res), CAL_OK);
    printf("rotation mode: %d samples, %d retained, coverage %.0f %%, rms %.3f uT, pred %.3f deg\n",
           res.quality.points_used, res.quality.points_refined, (double)res.quality.coverage_pct,
           (double)res.quality.residual_rms_ut, (double)res.quality.heading_error_deg);
    assert_true(res.quality.coverage_pct >= 70.0f);   /* the path itself covers 83 % */
    assert_true(res.quality.rotation_observed);
    struct heading_errors he;
    heading_error_grid_params(&d, &res.params, &he);
    printf("  heading error max: level %.4f deg, tilt %.4f deg\n", he.level_max_deg, he.tilt_max_deg);
    assert_true(he.level_max_deg < 0.2);
    assert_true(he.tilt_max_deg < 0.3);
}

/* ---- refusals ---- */

static enum cal_reason solve_points(const double (*m)[3], const double (*g)[3], int n,
                                    float expected, struct cal_result *res)
{
    static struct ellipsoid_acc acc;
    static struct cal_point_buffer buf;
    ellipsoid_acc_init(&acc, expected);
    cal_point_buffer_init(&buf);
    for (int i = 0; i < n; i++) {
        vec3f_t mf = vec3f((float)m[i][0], (float)m[i][1], (float)m[i][2]);
        vec3f_t gf = vec3f((float)g[i][0], (float)g[i][1], (float)g[i][2]);
        ellipsoid_acc_add(&acc, mf);
        cal_point_buffer_append(&buf, mf, gf);
    }
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    opt.min_points = 10;
    opt.expected_field_ut = expected;
    return cal_space_solve(&acc, buf.mag_ut, buf.acc_g, buf.n, &opt, res);
}

static void test_refuse_all_level_coplanar(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 5);
    struct synth_distortion d;
    synth_identity_distortion(&d, 50.0, 60.0);
    d.h[0] = 10.0;
    static double m[36][3], g[36][3];
    for (int i = 0; i < 36; i++) {
        double c[3][3], b[3];
        synth_euler_to_c(10.0 * i, 0.0, 0.0, c);
        synth_body(&d, c, b, g[i]);
        synth_measure(&d, b, 0.02, &rng, m[i]);
    }
    struct cal_result res;
    assert_int_equal(solve_points(m, g, 36, 0.0f, &res), CAL_FAIL_COPLANAR);
    assert_true(res.quality.spread_ratio < 0.001f);
    assert_string_equal(cal_reason_name(res.quality.reason), "COPLANAR");
    /* Nothing usable is handed out on failure. */
    assert_float_equal(res.params.a.m[0][0], 1.0f, 0.0f);
    assert_float_equal(res.params.c.x, 0.0f, 0.0f);
}

static void test_refuse_collinear(void **state)
{
    (void)state;
    static double m[20][3], g[20][3];
    for (int i = 0; i < 20; i++) {
        double t = -1.0 + 0.1 * i;
        m[i][0] = 10.0 + 40.0 * t;
        m[i][1] = -5.0 + 20.0 * t;
        m[i][2] = 30.0 * t;
        g[i][0] = 0.0;
        g[i][1] = 0.0;
        g[i][2] = 1.0;
    }
    struct cal_result res;
    assert_int_equal(solve_points(m, g, 20, 0.0f, &res), CAL_FAIL_COPLANAR);
}

static void test_refuse_too_few(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 1);
    static struct space_case sc;
    synth_identity_distortion(&sc.d, 50.0, 60.0);
    space_case_icosa(&sc, &rng, 0.0, 0);
    struct cal_result res;
    assert_int_equal(solve_points((const double(*)[3])sc.m, (const double(*)[3])sc.g, 9, 0.0f, &res),
                     CAL_FAIL_TOO_FEW_POINTS);
    /* SPACE_POINTS default needs 12 (ICD): 11 accumulated points are too few. */
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    struct ellipsoid_acc acc;
    ellipsoid_acc_init(&acc, 0.0f);
    for (int i = 0; i < 11; i++) {
        ellipsoid_acc_add(&acc, sc.buf.mag_ut[i]);
    }
    assert_int_equal(cal_space_solve(&acc, sc.buf.mag_ut, sc.buf.acc_g, 11, &opt, &res),
                     CAL_FAIL_TOO_FEW_POINTS);
    assert_int_equal(ellipsoid_fit_solve(&acc, 0.0f, &(struct ellipsoid_solution){0}), CAL_OK);
}

static void test_refuse_nan(void **state)
{
    (void)state;
    struct ellipsoid_acc acc;
    ellipsoid_acc_init(&acc, 0.0f);
    assert_int_equal(ellipsoid_acc_add(&acc, vec3f(NAN, 1.0f, 2.0f)), CAL_FAIL_INVALID_INPUT);
    assert_int_equal(ellipsoid_acc_add(&acc, vec3f(1.0f, INFINITY, 2.0f)), CAL_FAIL_INVALID_INPUT);
    assert_int_equal(ellipsoid_acc_add(&acc, vec3f(5000.0f, 0.0f, 0.0f)), CAL_FAIL_INVALID_INPUT);
    assert_int_equal(acc.count, 0);
    assert_int_equal(acc.centre_set, 0);
    struct cal_point_buffer buf;
    cal_point_buffer_init(&buf);
    assert_int_equal(cal_point_buffer_append(&buf, vec3f(1, 2, 3), vec3f(0, 0, NAN)), -1);
    assert_int_equal(cal_point_buffer_offer(&buf, vec3f(NAN, 2, 3), vec3f(0, 0, 1), 1.0f), -1);
    assert_int_equal(buf.n, 0);
    /* A NaN in the retained points refuses the whole solve. */
    struct synth_rng rng;
    synth_seed(&rng, 2);
    static struct space_case sc;
    synth_identity_distortion(&sc.d, 50.0, 60.0);
    space_case_icosa(&sc, &rng, 0.0, 0);
    sc.buf.acc_g[4].y = NAN;
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    struct cal_result res;
    assert_int_equal(cal_space_solve(&sc.acc, sc.buf.mag_ut, sc.buf.acc_g, sc.buf.n, &opt, &res),
                     CAL_FAIL_INVALID_INPUT);
}

/* Points on a one-sheet hyperboloid x² + y² − z²/4 = r², well spread. */
static void test_refuse_hyperboloid(void **state)
{
    (void)state;
    static double m[24][3], g[24][3];
    for (int i = 0; i < 24; i++) {
        double t = -1.0 + 2.0 * (i % 6) / 5.0;   /* height parameter */
        double phi = 0.7 * i;
        double rad = 30.0 * sqrt(1.0 + t * t);
        m[i][0] = 5.0 + rad * cos(phi);
        m[i][1] = -3.0 + rad * sin(phi);
        m[i][2] = 60.0 * t;
        g[i][0] = 0.0;
        g[i][1] = 0.0;
        g[i][2] = 1.0;
    }
    struct cal_result res;
    assert_int_equal(solve_points(m, g, 24, 0.0f, &res), CAL_FAIL_NOT_ELLIPSOID);
}

static void dense_points(struct synth_distortion *d, struct synth_rng *rng, double noise,
                         double (*m)[3], double (*g)[3], int n)
{
    for (int i = 0; i < n; i++) {
        double c[3][3], b[3];
        synth_euler_to_c(synth_uniform(rng, 0, 360), synth_uniform(rng, -80, 80),
                         synth_uniform(rng, -180, 180), c);
        synth_body(d, c, b, g[i]);
        synth_measure(d, b, noise, rng, m[i]);
    }
}

static void test_refuse_huge_noise(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 11);
    struct synth_distortion d;
    synth_identity_distortion(&d, 50.0, 60.0);
    static double m[64][3], g[64][3];
    dense_points(&d, &rng, 2.5, m, g, 64);   /* 5 % of the field */
    struct cal_result res;
    assert_int_equal(solve_points(m, g, 64, 0.0f, &res), CAL_FAIL_RESIDUAL_TOO_LARGE);
    assert_true(res.quality.residual_pct > 2.0f);
    /* The same geometry with sensor-grade noise passes. */
    dense_points(&d, &rng, 0.05, m, g, 64);
    assert_int_equal(solve_points(m, g, 64, 0.0f, &res), CAL_OK);
}

static void test_refuse_field_implausible(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 13);
    struct synth_distortion d;
    static double m[40][3], g[40][3];
    struct cal_result res;
    synth_identity_distortion(&d, 120.0, 60.0);   /* no expected field: outside 15..80 */
    dense_points(&d, &rng, 0.05, m, g, 40);
    assert_int_equal(solve_points(m, g, 40, 0.0f, &res), CAL_FAIL_FIELD_IMPLAUSIBLE);
    assert_float_equal(res.quality.field_ut, 120.0f, 0.5f);
    synth_identity_distortion(&d, 25.0, 60.0);    /* expected 50, fitted 25 */
    dense_points(&d, &rng, 0.02, m, g, 40);
    assert_int_equal(solve_points(m, g, 40, 50.0f, &res), CAL_FAIL_FIELD_IMPLAUSIBLE);
    assert_int_equal(solve_points(m, g, 40, 26.0f, &res), CAL_OK);
}

static void test_refuse_soft_iron_extreme(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 17);
    struct synth_distortion d;
    synth_identity_distortion(&d, 50.0, 60.0);
    d.w[0][0] = 0.35;
    d.w[1][1] = 1.2;
    d.w[2][2] = 1.4;   /* axis ratio 4 */
    d.a[0][0] = 0.35; d.a[1][1] = 1.2; d.a[2][2] = 1.4;
    d.s[0][0] = 1.0 / 0.35; d.s[1][1] = 1.0 / 1.2; d.s[2][2] = 1.0 / 1.4;
    static double m[40][3], g[40][3];
    dense_points(&d, &rng, 0.02, m, g, 40);
    struct cal_result res;
    assert_int_equal(solve_points(m, g, 40, 0.0f, &res), CAL_FAIL_SOFT_IRON_IMPLAUSIBLE);
}

/* Observability of the rotation: level points see only tilt-axis rotations. */
static void test_rotation_observability(void **state)
{
    (void)state;
    struct synth_distortion d;
    synth_identity_distortion(&d, 50.0, 60.0);
    vec3f_t b[24], a[24];
    /* Level, 24 headings: east is horizontal, so the Z axis is unobservable. */
    double rot[3][3];
    synth_euler_to_c(0.0, 1.0, -1.5, rot);   /* a 1.8° tilt-axis rotation to recover */
    for (int i = 0; i < 24; i++) {
        double c[3][3], bb[3], g[3];
        synth_euler_to_c(15.0 * i, 0.0, 0.0, c);
        synth_body(&d, c, bb, g);
        /* W(m−h) = Rᵀ·b: the rotation to recover is R. */
        double rb[3];
        for (int k = 0; k < 3; k++) {
            rb[k] = rot[0][k] * bb[0] + rot[1][k] * bb[1] + rot[2][k] * bb[2];
        }
        b[i] = vec3f((float)rb[0], (float)rb[1], (float)rb[2]);
        a[i] = vec3f((float)g[0], (float)g[1], (float)g[2]);
    }
    struct cal_rotation_result rr;
    assert_int_equal(cal_rotation_solve(NULL, vec3f(0, 0, 0), b, a, 24, 8, &rr), CAL_OK);
    assert_int_equal(rr.observed_axes, 2);
    assert_true(rr.info_min < 1e-4f);
    assert_float_equal(rr.dip_deg, 60.0f, 0.01f);
    /* Tilt part recovered: R·b has the right dip at every point. */
    for (int i = 0; i < 24; i++) {
        vec3f_t cb = mat3f_mul_vec(&rr.r, b[i]);
        float s = vec3f_dot(cb, a[i]) / vec3f_norm(cb);
        assert_float_equal(s, sinf(60.0f * 0.017453293f), 2e-5f);
    }
    /* Diverse attitudes: all three axes observed. */
    struct synth_rng rng;
    synth_seed(&rng, 4);
    static struct space_case sc;
    synth_identity_distortion(&sc.d, 50.0, 60.0);
    space_case_icosa(&sc, &rng, 0.0, 0);
    for (int i = 0; i < 12; i++) {
        b[i] = sc.buf.mag_ut[i];
        a[i] = sc.buf.acc_g[i];
    }
    assert_int_equal(cal_rotation_solve(NULL, vec3f(0, 0, 0), b, a, 12, 8, &rr), CAL_OK);
    assert_int_equal(rr.observed_axes, 3);
    assert_true(rr.angle_deg < 0.01f);
}

static void test_reason_names(void **state)
{
    (void)state;
    assert_string_equal(cal_reason_name(CAL_OK), "OK");
    assert_string_equal(cal_reason_name(CAL_FAIL_TOO_FEW_POINTS), "TOO_FEW_POINTS");
    assert_string_equal(cal_reason_name(CAL_FAIL_NOT_ELLIPSOID), "NOT_ELLIPSOID");
    assert_string_equal(cal_reason_name(CAL_FAIL_FIELD_IMPLAUSIBLE), "FIELD_IMPLAUSIBLE");
    assert_string_equal(cal_reason_name(CAL_FAIL_RESIDUAL_TOO_LARGE), "RESIDUAL_TOO_LARGE");
    assert_string_equal(cal_reason_name(CAL_FAIL_SOFT_IRON_IMPLAUSIBLE), "SOFT_IRON_IMPLAUSIBLE");
    assert_string_equal(cal_reason_name(CAL_FAIL_NUMERICAL), "NUMERICAL");
    assert_string_equal(cal_reason_name(CAL_REASON_COUNT), "UNKNOWN");
    assert_string_equal(cal_reason_name((enum cal_reason)-3), "UNKNOWN");
    for (int r = 0; r < CAL_REASON_COUNT; r++) {
        assert_true(strlen(cal_reason_advice((enum cal_reason)r)) > 5);
    }
}

static void test_struct_sizes(void **state)
{
    (void)state;
    printf("sizeof: ellipsoid_acc %zu, ellipsoid_solution %zu, cal_point_buffer %zu, "
           "cal_result %zu, cal_rotation_result %zu\n",
           sizeof(struct ellipsoid_acc), sizeof(struct ellipsoid_solution),
           sizeof(struct cal_point_buffer), sizeof(struct cal_result),
           sizeof(struct cal_rotation_result));
    assert_true(sizeof(struct ellipsoid_acc) <= 1024);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_space_truth_12_points),
        cmocka_unit_test(test_space_noise_free_exact),
        cmocka_unit_test(test_space_ellipsoid_through_origin),
        cmocka_unit_test(test_space_rotation_decimated),
        cmocka_unit_test(test_refuse_all_level_coplanar),
        cmocka_unit_test(test_refuse_collinear),
        cmocka_unit_test(test_refuse_too_few),
        cmocka_unit_test(test_refuse_nan),
        cmocka_unit_test(test_refuse_hyperboloid),
        cmocka_unit_test(test_refuse_huge_noise),
        cmocka_unit_test(test_refuse_field_implausible),
        cmocka_unit_test(test_refuse_soft_iron_extreme),
        cmocka_unit_test(test_rotation_observability),
        cmocka_unit_test(test_reason_names),
        cmocka_unit_test(test_struct_sizes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
