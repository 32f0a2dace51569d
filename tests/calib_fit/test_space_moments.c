/*
 * Issue 10 part 3: the space solve from the accumulators alone (cal_space_moments.h),
 * against known distortions (synth.h, double precision): hard iron, A = R·W, and the
 * heading at new attitudes; with an accelerometer offset in the points' gravity, recovered
 * (cal_acc_offset.h) and taken out of the rotation step. The moments' residual RMS against
 * the same figure from the points, and the direction cells against known cell sets.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "calib/cal_acc_offset.h"
#include "calib/cal_direction_cells.h"
#include "calib/cal_space_moments.h"
#include "calib/ellipsoid_moments.h"
#include "synth.h"

static vec3f_t vf(const double v[3]) { return vec3f((float)v[0], (float)v[1], (float)v[2]); }

struct run {
    double worst_h_ut, worst_a, worst_heading_deg, worst_offset_g, worst_rms_rel;
    double worst_heading_points_deg; /* the same data through cal_space_solve (points) */
    double worst_excess_deg;         /* largest moments − points heading error, per case */
};

static double heading_error(const struct synth_distortion *d, const struct onsite_params *p)
{
    double worst = 0.0;
    for (int k = 0; k < 24; k++) {
        double c[3][3], b[3], g[3], m1[3];
        synth_euler_to_c(15.0 * k, (k % 3 - 1) * 40.0, (k % 4 - 1.5) * 30.0, c);
        synth_body(d, c, b, g);
        synth_measure(d, b, 0.0, NULL, m1);
        vec3f_t mc = onsite_apply(p, vf(m1));
        double md[3] = {mc.x, mc.y, mc.z};
        worst = fmax(worst, fabs(synth_angle_diff_deg(synth_heading_deg(g, md), synth_heading_deg(g, b))));
    }
    return worst;
}

static void one_case_given(unsigned long long seed, double noise_ut, int with_offset, int give_offset, struct run *w)
{
    struct synth_rng rng;
    synth_seed(&rng, seed);
    struct synth_ranges ranges;
    synth_default_ranges(&ranges);
    ranges.noise_max_ut = 0.0;
    ranges.dip_max_deg = 75.0;
    struct synth_distortion d;
    synth_random_distortion(&rng, &ranges, &d);
    d.noise_ut = noise_ut;
    double off[3] = {0, 0, 0};
    if (with_offset) {
        for (int k = 0; k < 3; k++) {
            off[k] = synth_uniform(&rng, -0.001, 0.001);
        }
    }
    struct ellipsoid_acc acc;
    struct cal_rotation_acc_static rot;
    struct cal_acc_offset_acc acc_off;
    ellipsoid_acc_init(&acc, (float)d.field_ut);
    cal_rotation_acc_static_init(&rot, (float)d.field_ut);
    cal_acc_offset_init(&acc_off);
    vec3f_t pts[24], acc_pts[24];
    for (int i = 0; i < 24; i++) {
        double c[3][3], b[3], g[3], m1[3];
        synth_icosa_attitude(&d, i % 12, i < 12 ? 0.0 : 37.0, c);
        synth_body(&d, c, b, g);
        synth_measure(&d, b, noise_ut, &rng, m1);
        double a[3] = {g[0] + off[0], g[1] + off[1], g[2] + off[2]};
        pts[i] = vf(m1);
        acc_pts[i] = vf(a);
        assert_int_equal(ellipsoid_acc_add(&acc, vf(m1)), CAL_OK);
        assert_int_equal(cal_rotation_acc_static_add(&rot, vf(m1), vf(a)), CAL_OK);
        assert_int_equal(cal_acc_offset_add(&acc_off, vf(a)), 0);
    }
    struct cal_acc_offset_result ao;
    cal_acc_offset_solve(&acc_off, 0.0f, &ao);
    assert_int_equal(ao.status, CAL_ACC_OFFSET_ESTIMATED);
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    opt.expected_field_ut = (float)d.field_ut;
    if (give_offset) {
        opt.acc_offset_g = ao.offset_sensor_g;
        opt.acc_offset_std_err_g = ao.std_err_g;
    }
    struct cal_result res;
    assert_int_equal(cal_space_solve_moments(&acc, &rot.h, &opt, 100.0f, &res), CAL_OK);
    const float bo[3] = {ao.offset_sensor_g.x, ao.offset_sensor_g.y, ao.offset_sensor_g.z};
    for (int k = 0; k < 3; k++) {
        w->worst_offset_g = fmax(w->worst_offset_g, fabs(bo[k] - off[k]));
    }
    const float hv[3] = {res.hard_iron_ut.x, res.hard_iron_ut.y, res.hard_iron_ut.z};
    for (int k = 0; k < 3; k++) {
        w->worst_h_ut = fmax(w->worst_h_ut, fabs(hv[k] - d.h[k]));
        for (int j = 0; j < 3; j++) {
            w->worst_a = fmax(w->worst_a, fabs(res.params.a.m[k][j] - d.a[k][j]));
        }
    }
    /* Residual RMS from the moments = the same from the points (sphere or full model). */
    struct ellipsoid_solution sol = {res.hard_iron_ut, res.soft_w, res.quality.field_ut, res.quality.field_ut, 1.0f, 0.0f};
    float rms_pts = ellipsoid_residual_rms_ut(&sol, pts, 24);
    float rms_mom = ellipsoid_moments_residual_rms_ut(&acc, &sol);
    if (noise_ut > 0.0) {
        w->worst_rms_rel = fmax(w->worst_rms_rel, fabs(rms_mom - rms_pts) / rms_pts);
    }
    /* Heading at new attitudes, through the float correction, against the truth; and the
     * points-based solve of the same data for comparison. */
    double e_mom = heading_error(&d, &res.params);
    w->worst_heading_deg = fmax(w->worst_heading_deg, e_mom);
    struct cal_result res_pts;
    assert_int_equal(cal_space_solve(&acc, pts, acc_pts, 24, &opt, &res_pts), CAL_OK);
    double e_pts = heading_error(&d, &res_pts.params);
    w->worst_heading_points_deg = fmax(w->worst_heading_points_deg, e_pts);
    w->worst_excess_deg = fmax(w->worst_excess_deg, e_mom - e_pts);
    if (getenv("DBG") && e_mom - e_pts > 0.05) {
        printf("seed %llu: mom %.3f pts %.3f rot %d/%d sphere %d/%d dip %.1f/%.1f true %.1f h err %.3f/%.3f "
               "R00 %.5f/%.5f R01 %.5f/%.5f R12 %.5f/%.5f\n",
               seed, e_mom, e_pts, res.quality.rotation_observed, res_pts.quality.rotation_observed,
               res.quality.hard_iron_only, res_pts.quality.hard_iron_only, (double)res.quality.dip_deg,
               (double)res_pts.quality.dip_deg, d.dip_deg, fabs(res.hard_iron_ut.x - d.h[0]),
               fabs(res_pts.hard_iron_ut.x - d.h[0]), (double)res.rotation.m[0][0], (double)res_pts.rotation.m[0][0],
               (double)res.rotation.m[0][1], (double)res_pts.rotation.m[0][1], (double)res.rotation.m[1][2],
               (double)res_pts.rotation.m[1][2]);
    }
}

static void one_case(unsigned long long seed, double noise_ut, int with_offset, struct run *w)
{
    one_case_given(seed, noise_ut, with_offset, 1, w);
}

static void test_moments_solve_recovers_known_distortions(void **state)
{
    (void)state;
    struct run w = {0};
    for (unsigned long long s = 1; s <= 40; s++) {
        one_case(s, 0.0, 1, &w);
    }
    printf("noise-free, 40 cases: |h| %.2e uT, A %.2e, offset %.2e g, heading %.4f deg\n", w.worst_h_ut, w.worst_a,
           w.worst_offset_g, w.worst_heading_deg);
    assert_true(w.worst_h_ut < 0.01 && w.worst_a < 3e-4 && w.worst_offset_g < 2e-6 && w.worst_heading_deg < 0.01);
    struct run n = {0};
    for (unsigned long long s = 100; s < 140; s++) {
        one_case(s, 0.05, 1, &n);
    }
    printf("50 nT, 40 cases: |h| %.3f uT, A %.2e, offset %.2e g, heading %.3f deg (points solve %.3f, worst "
           "excess %.3f), rms moments/points %.2e\n",
           n.worst_h_ut, n.worst_a, n.worst_offset_g, n.worst_heading_deg, n.worst_heading_points_deg,
           n.worst_excess_deg, n.worst_rms_rel);
    /* No loss of accuracy against the points-based solve of the same data. */
    assert_true(n.worst_h_ut < 0.1 && n.worst_rms_rel < 0.02);
    /* Measured: 0.302° against 0.303°, worst excess 0.001° (without the radial term of the
     * static rotation moments: 0.554°, excess 0.25°). */
    assert_true(n.worst_heading_deg <= 1.05 * n.worst_heading_points_deg + 0.01 && n.worst_excess_deg < 0.02);
}

/* An accelerometer offset left in the rotation step tilts the solved rotation; removed, it
 * does not (the same noise-free data, the offset given to the solve or not). */
static void test_offset_matters_in_rotation_step(void **state)
{
    (void)state;
    double with_worst = 0.0, without_worst = 0.0;
    for (unsigned long long s = 1; s <= 10; s++) {
        struct run with = {0}, without = {0};
        one_case_given(s, 0.0, 1, 1, &with);
        one_case_given(s, 0.0, 1, 0, &without);
        with_worst = fmax(with_worst, with.worst_heading_deg);
        without_worst = fmax(without_worst, without.worst_heading_deg);
    }
    printf("offsets to 1 mg, 10 cases: heading %.4f deg with the offset removed, %.4f deg without\n", with_worst,
           without_worst);
    assert_true(with_worst < 0.01 && without_worst > 0.03);
}

static void test_direction_cells(void **state)
{
    (void)state;
    struct cal_direction_cells c;
    cal_direction_cells_init(&c);
    const vec3f_t centre = vec3f(20.0f, -10.0f, 5.0f);
    /* The centre of each of the 24 cells, 50 µT from the hard iron: all hit. Opposite pairs
     * first, so the box is centred from the second sample on. */
    for (int band = 0; band < 4; band++) {
        for (int sec = 0; sec < 6; sec++) {
            float z = -0.75f + 0.5f * (float)band, lon = -3.14159265f + (0.5f + (float)sec) * 1.04719755f;
            float r = sqrtf(1.0f - z * z);
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                vec3f_t d = vec3f((float)sgn * r * cosf(lon), (float)sgn * r * sinf(lon), (float)sgn * z);
                cal_direction_cells_add(&c, vec3f_add(centre, vec3f_scale(d, 50.0f)), 0.0f);
            }
        }
    }
    assert_true(fabsf(cal_direction_cells_pct(&c) - 100.0f) < 1e-3f);
    /* Points on one small cap (a level turn at one tilt): few cells. */
    cal_direction_cells_init(&c);
    for (int k = 0; k < 36; k++) {
        float a = 0.1745f * (float)k;
        cal_direction_cells_add(&c, vec3f_add(centre, vec3f(25.0f * cosf(a), 25.0f * sinf(a), 43.0f)), 0.0f);
    }
    assert_true(cal_direction_cells_pct(&c) <= 100.0f * 8.0f / 24.0f);
    cal_direction_cells_add(&c, vec3f(NAN, 0.0f, 0.0f), 0.0f); /* ignored */
    assert_int_equal(c.n, 36);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_moments_solve_recovers_known_distortions),
        cmocka_unit_test(test_offset_matters_in_rotation_step),
        cmocka_unit_test(test_direction_cells),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
