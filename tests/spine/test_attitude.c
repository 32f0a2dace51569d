/* Seed eqs. 1–3 (calib/attitude.c) against synthetic fields of known attitudes. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>

#include "calib/attitude.h"
#include "ref_math.h"

#define FIELD_UT 50.0
#define DIP_DEG 60.0

static vec3f_t to_f(rvec v) { return vec3f((float)v.v[0], (float)v.v[1], (float)v.v[2]); }

static int finite_out(const struct attitude *a)
{
    return isfinite(a->heading_deg) && isfinite(a->pitch_deg) && isfinite(a->roll_deg) &&
           isfinite(a->level_mag.x) && isfinite(a->level_mag.y) && isfinite(a->level_mag.z);
}

static void in_ranges(const struct attitude *a)
{
    assert_true(finite_out(a));
    assert_true(a->heading_deg >= 0.0f && a->heading_deg < 360.0f);
    assert_true(a->pitch_deg >= -90.0f && a->pitch_deg <= 90.0f);
    assert_true(a->roll_deg > -180.0f && a->roll_deg <= 180.0f);
}

/* Worst errors seen, printed at the end of the grid test. */
static double worst_h, worst_p, worst_r;

static void check_attitude(double h, double p, double r, double tol_h, double tol_p, double tol_r)
{
    rvec mag, acc;
    ref_body_vectors(h, p, r, FIELD_UT, DIP_DEG, &mag, &acc);
    struct attitude a;
    attitude_compute(to_f(acc), to_f(mag), &a);
    in_ranges(&a);
    double eh = ref_angle_diff(a.heading_deg, h), ep = fabs(a.pitch_deg - p), er = ref_angle_diff(a.roll_deg, r);
    if (eh > worst_h) worst_h = eh;
    if (ep > worst_p) worst_p = ep;
    if (er > worst_r) worst_r = er;
    if (eh >= tol_h || ep >= tol_p || er >= tol_r) {
        print_error("attitude (%.3f, %.3f, %.3f): got (%.6f, %.6f, %.6f) flags %u\n", h, p, r,
                    (double)a.heading_deg, (double)a.pitch_deg, (double)a.roll_deg, a.flags);
    }
    assert_true(eh < tol_h);
    assert_true(ep < tol_p);
    assert_true(er < tol_r);
    assert_int_equal(a.flags, 0);
}

static void test_level_cardinal(void **state)
{
    (void)state;
    const double headings[] = {0.0, 90.0, 180.0, 270.0, 359.99, 0.01, 45.0, 225.0};
    for (unsigned i = 0; i < sizeof headings / sizeof headings[0]; i++) {
        check_attitude(headings[i], 0.0, 0.0, 0.001, 0.001, 0.001);
    }
    /* Exactly level, heading 90: body field (0, −H, Z) gives exactly 90. */
    struct attitude a;
    attitude_compute(vec3f(0, 0, 1), vec3f(0, -20.0f, 40.0f), &a);
    assert_true(fabsf(a.heading_deg - 90.0f) < 1e-4f);
    /* Level, north: heading 0 exactly (not 360). */
    attitude_compute(vec3f(0, 0, 1), vec3f(20.0f, 0, 40.0f), &a);
    assert_true(a.heading_deg == 0.0f);
    assert_true(a.pitch_deg == 0.0f && a.roll_deg == 0.0f);
    /* Level: the levelled field equals the body field. */
    assert_true(fabsf(a.level_mag.x - 20.0f) < 1e-5f && fabsf(a.level_mag.z - 40.0f) < 1e-5f);
}

static void test_near_wrap(void **state)
{
    (void)state;
    const double near[] = {359.99, 359.999, 0.01, 0.001};
    for (unsigned i = 0; i < sizeof near / sizeof near[0]; i++) {
        check_attitude(near[i], 10.0, -20.0, 0.001, 0.001, 0.001);
        check_attitude(near[i], -30.0, 40.0, 0.001, 0.001, 0.001);
    }
}

static void test_steep_pitch(void **state)
{
    (void)state;
    /* At ±89° the horizontal projection of X is only cos 89° = 0.017 long: float32
     * rounding of the inputs is amplified ~57 times in roll and heading. */
    const double headings[] = {0.0, 77.0, 181.0, 300.0};
    for (unsigned i = 0; i < 4; i++) {
        check_attitude(headings[i], 89.0, 0.0, 0.01, 0.001, 0.01);
        check_attitude(headings[i], -89.0, 0.0, 0.01, 0.001, 0.01);
        check_attitude(headings[i], 89.0, 30.0, 0.01, 0.001, 0.01);
    }
}

static void test_roll_180(void **state)
{
    (void)state;
    const double rolls[] = {180.0, -180.0, 179.99, -179.99};
    const double headings[] = {0.0, 123.0, 359.99};
    for (unsigned i = 0; i < 4; i++) {
        for (unsigned j = 0; j < 3; j++) {
            check_attitude(headings[j], 0.0, rolls[i], 0.001, 0.001, 0.001);
            check_attitude(headings[j], 20.0, rolls[i], 0.001, 0.001, 0.001);
        }
    }
    /* Upside down exactly, with either zero sign of y: roll is +180, never −180. */
    struct attitude a;
    attitude_compute(vec3f(0.0f, 0.0f, -1.0f), vec3f(20.0f, 0.0f, -40.0f), &a);
    assert_true(a.roll_deg == 180.0f);
    assert_true(fabsf(a.pitch_deg) < 1e-6f);
    assert_true(a.heading_deg < 1e-4f || a.heading_deg > 359.9999f);
    attitude_compute(vec3f(0.0f, -0.0f, -1.0f), vec3f(20.0f, 0.0f, -40.0f), &a);
    assert_true(a.roll_deg == 180.0f);
    /* Roll −179.99: reported as −179.99, inside (−180, 180]. */
    attitude_compute(vec3f(0.0f, -sinf(179.99f * (float)REF_D2R), cosf(179.99f * (float)REF_D2R)),
                     vec3f(20.0f, 0.0f, 40.0f), &a);
    assert_true(a.roll_deg < -179.98f && a.roll_deg > -180.0f);
}

static void test_grid(void **state)
{
    (void)state;
    worst_h = worst_p = worst_r = 0.0;
    for (double h = 0.0; h < 360.0; h += 15.0) {
        for (double p = -60.0; p <= 60.0; p += 10.0) {
            for (double r = -60.0; r <= 60.0; r += 10.0) {
                check_attitude(h + 0.37, p + 0.11, r - 0.23, 0.001, 0.001, 0.001);
            }
        }
    }
    print_message("grid |h,p,r| <= 60: worst errors heading %.2e pitch %.2e roll %.2e deg\n",
                  worst_h, worst_p, worst_r);
}

/* Dip and field strength do not matter (only directions do): weak equatorial to strong
 * polar fields, and the accelerometer in any unit. */
static void test_field_independence(void **state)
{
    (void)state;
    const double dips[] = {-70.0, 0.0, 30.0, 80.0};
    const double fields[] = {22.0, 65.0, 0.5};
    for (unsigned i = 0; i < 4; i++) {
        for (unsigned j = 0; j < 3; j++) {
            rvec mag, acc;
            ref_body_vectors(200.0, 25.0, -35.0, fields[j], dips[i], &mag, &acc);
            struct attitude a;
            attitude_compute(vec3f_scale(to_f(acc), 9.80665f), to_f(mag), &a);
            in_ranges(&a);
            assert_true(ref_angle_diff(a.heading_deg, 200.0) < 0.001);
            assert_true(fabs(a.pitch_deg - 25.0) < 0.001);
            assert_true(ref_angle_diff(a.roll_deg, -35.0) < 0.001);
        }
    }
}

static void test_pitch_90_exact(void **state)
{
    (void)state;
    struct attitude a;
    /* Nose straight up: the X axis reads −1 g. */
    attitude_compute(vec3f(-1.0f, 0.0f, 0.0f), vec3f(-40.0f, 0.0f, 20.0f), &a);
    assert_true(finite_out(&a));
    assert_true(a.pitch_deg == 90.0f);
    assert_true(a.flags & ATT_HEADING_UNDEFINED);
    assert_true(a.flags & ATT_NEAR_VERTICAL);
    assert_false(a.flags & (ATT_ACC_INVALID | ATT_MAG_INVALID));
    assert_true(a.heading_deg == 0.0f);
    assert_true(a.roll_deg > -180.0f && a.roll_deg <= 180.0f);

    attitude_compute(vec3f(1.0f, 0.0f, 0.0f), vec3f(40.0f, 0.0f, -20.0f), &a);
    assert_true(finite_out(&a));
    assert_true(a.pitch_deg == -90.0f);
    assert_true(a.flags & ATT_HEADING_UNDEFINED);
    assert_true(a.heading_deg == 0.0f);

    /* Just inside the limit still has a heading; just beyond does not. */
    rvec mag, acc;
    ref_body_vectors(10.0, 89.4, 0.0, FIELD_UT, DIP_DEG, &mag, &acc);
    attitude_compute(to_f(acc), to_f(mag), &a);
    assert_false(a.flags & ATT_HEADING_UNDEFINED);
    ref_body_vectors(10.0, 89.6, 0.0, FIELD_UT, DIP_DEG, &mag, &acc);
    attitude_compute(to_f(acc), to_f(mag), &a);
    assert_true(a.flags & ATT_HEADING_UNDEFINED);
    assert_true(finite_out(&a));
}

static void test_zero_vectors(void **state)
{
    (void)state;
    struct attitude a;
    attitude_compute(vec3f(0, 0, 0), vec3f(20.0f, 0, 40.0f), &a);
    assert_true(finite_out(&a));
    assert_true(a.flags & ATT_ACC_INVALID);
    assert_true(a.flags & ATT_HEADING_UNDEFINED);
    assert_true(a.heading_deg == 0.0f && a.pitch_deg == 0.0f && a.roll_deg == 0.0f);

    /* Zero field: tilt still known, heading not. */
    rvec mag, acc;
    ref_body_vectors(0.0, 12.0, -7.0, FIELD_UT, DIP_DEG, &mag, &acc);
    attitude_compute(to_f(acc), vec3f(0, 0, 0), &a);
    assert_true(finite_out(&a));
    assert_true(a.flags & ATT_MAG_INVALID);
    assert_true(a.flags & ATT_HEADING_UNDEFINED);
    assert_false(a.flags & ATT_ACC_INVALID);
    assert_true(fabs(a.pitch_deg - 12.0) < 0.001 && fabs(a.roll_deg + 7.0) < 0.001);
    assert_true(a.heading_deg == 0.0f);

    /* A purely vertical field (at the magnetic pole) has no heading. */
    attitude_compute(vec3f(0, 0, 1), vec3f(0, 0, 50.0f), &a);
    assert_true(finite_out(&a));
    assert_true(a.flags & ATT_HEADING_UNDEFINED);
    assert_false(a.flags & ATT_MAG_INVALID);
}

static void test_nan_inf_inputs(void **state)
{
    (void)state;
    const float bad[] = {NAN, INFINITY, -INFINITY};
    struct attitude a;
    for (unsigned i = 0; i < 3; i++) {
        for (int axis = 0; axis < 3; axis++) {
            float v[3] = {0.1f, -0.2f, 0.97f};
            v[axis] = bad[i];
            attitude_compute(vec3f(v[0], v[1], v[2]), vec3f(20.0f, 3.0f, 40.0f), &a);
            assert_true(finite_out(&a));
            assert_true(a.flags & ATT_ACC_INVALID);
            assert_true(a.flags & ATT_HEADING_UNDEFINED);

            float m[3] = {20.0f, 3.0f, 40.0f};
            m[axis] = bad[i];
            attitude_compute(vec3f(0.1f, -0.2f, 0.97f), vec3f(m[0], m[1], m[2]), &a);
            assert_true(finite_out(&a));
            assert_true(a.flags & ATT_MAG_INVALID);
            assert_true(a.flags & ATT_HEADING_UNDEFINED);
            assert_false(a.flags & ATT_ACC_INVALID);
            in_ranges(&a);
        }
    }
}

/* Finite but huge readings: only their direction matters, so the attitude is still right
 * (the squares of 1e30 overflow float32; the code must not form them unscaled). */
static void test_huge_values(void **state)
{
    (void)state;
    const float scales[] = {1e30f, 1e19f, 1e-3f, 3e36f};
    rvec mag, acc;
    ref_body_vectors(250.0, -20.0, 35.0, FIELD_UT, DIP_DEG, &mag, &acc);
    for (unsigned i = 0; i < 4; i++) {
        struct attitude a;
        attitude_compute(vec3f_scale(to_f(acc), scales[i]), vec3f_scale(to_f(mag), scales[i]), &a);
        if (!finite_out(&a) || a.flags != 0) {
            print_error("scale %g: flags %u, h %g p %g r %g\n", (double)scales[i], a.flags,
                        (double)a.heading_deg, (double)a.pitch_deg, (double)a.roll_deg);
        }
        assert_true(finite_out(&a));
        assert_int_equal(a.flags, 0);
        assert_true(ref_angle_diff(a.heading_deg, 250.0) < 0.001);
        assert_true(fabs(a.pitch_deg + 20.0) < 0.001);
        assert_true(ref_angle_diff(a.roll_deg, 35.0) < 0.001);
    }
    /* Vectors whose length itself exceeds float32 range: outputs stay finite and flagged
     * or correct — never NaN. */
    struct attitude a;
    attitude_compute(vec3f(FLT_MAX, FLT_MAX, FLT_MAX), vec3f(-FLT_MAX, FLT_MAX, FLT_MAX), &a);
    assert_true(finite_out(&a));
    assert_true(a.heading_deg >= 0.0f && a.heading_deg < 360.0f);
    attitude_compute(vec3f(0, 0, 1), vec3f(FLT_MAX, 0, FLT_MAX), &a);
    assert_true(finite_out(&a));
    assert_true(a.heading_deg >= 0.0f && a.heading_deg < 360.0f);
    /* Denormal-small accelerometer. */
    attitude_compute(vec3f(0, 0, 1e-40f), vec3f(20.0f, 0, 40.0f), &a);
    assert_true(finite_out(&a));
}

static void test_wrap_helpers(void **state)
{
    (void)state;
    assert_true(angle_wrap_360(360.0f) == 0.0f);
    assert_true(angle_wrap_360(-90.0f) == 270.0f);
    assert_true(angle_wrap_360(725.0f) == 5.0f);
    float w = angle_wrap_360(-1e-6f);
    assert_true(w >= 0.0f && w < 360.0f);
    assert_true(angle_wrap_360(NAN) == 0.0f);
    assert_true(angle_wrap_180(180.0f) == 180.0f);
    assert_true(angle_wrap_180(-180.0f) == 180.0f);
    assert_true(angle_wrap_180(190.0f) == -170.0f);
    assert_true(angle_wrap_180(-190.0f) == 170.0f);
    assert_true(angle_wrap_180(0.0f) == 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_level_cardinal), cmocka_unit_test(test_near_wrap),
        cmocka_unit_test(test_steep_pitch),    cmocka_unit_test(test_roll_180),
        cmocka_unit_test(test_grid),           cmocka_unit_test(test_field_independence),
        cmocka_unit_test(test_pitch_90_exact), cmocka_unit_test(test_zero_vectors),
        cmocka_unit_test(test_nan_inf_inputs), cmocka_unit_test(test_huge_values),
        cmocka_unit_test(test_wrap_helpers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
