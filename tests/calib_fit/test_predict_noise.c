/* Issue 10 part 2: the noise behind the reported figure (cal_predict_noise_ut), the figure
 * of PLANE_POINTS with reference headings, and the assumed part of a level figure. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "calib/cal_plane_predict.h"
#include "calib/cal_predict.h"
#include "calib/cal_quality.h"

/* χ²(3) 99 % point from the table (11.345), per degree of freedom. */
#define CHI2_3_99_PER_DOF (11.345f / 3.0f)

/* sigma on the residual's footing for n points, np parameters. */
static float footing(float sigma, int n, int np)
{
    return sigma * sqrtf((float)(n - np) / (float)n);
}

/* A residual as large as the point noise predicts: σ is the point noise. */
static void residual_like_noise_gives_point_noise(void **state)
{
    (void)state;
    const float p = 0.01f;
    assert_float_equal(cal_predict_noise_ut(footing(p, 12, 9), 12, 9, p), footing(p, 12, 9), 1e-7f);
    /* A residual below it (chance) does not lower σ either. */
    assert_float_equal(cal_predict_noise_ut(0.1f * footing(p, 12, 9), 12, 9, p), footing(p, 12, 9), 1e-7f);
    /* Up to the 99 % point of noise alone: still the point noise. */
    float at99 = footing(p * sqrtf(CHI2_3_99_PER_DOF * 0.99f), 12, 9);
    assert_float_equal(cal_predict_noise_ut(at99, 12, 9, p), footing(p, 12, 9), 1e-7f);
}

/* Without a known point noise the residual is all there is. */
static void unknown_point_noise_keeps_residual(void **state)
{
    (void)state;
    assert_float_equal(cal_predict_noise_ut(0.02f, 12, 9, 0.0f), 0.02f, 0.0f);
    assert_float_equal(cal_predict_noise_ut(0.02f, 12, 9, NAN), 0.02f, 0.0f);
    assert_float_equal(cal_predict_noise_ut(0.02f, 9, 9, 0.01f), 0.02f, 0.0f);
}

/* A residual ten times the noise: a misfit of s² − χ²₉₉/k·p² on top of p². */
static void misfit_counts_beyond_noise(void **state)
{
    (void)state;
    const float p = 0.01f, s = 0.1f;
    float expect_sigma = sqrtf(p * p + s * s - CHI2_3_99_PER_DOF * p * p);
    float got_sigma = cal_predict_noise_ut(footing(s, 12, 9), 12, 9, p) / sqrtf(3.0f / 12.0f);
    assert_float_equal(got_sigma, expect_sigma, 0.002f * expect_sigma);
}

/* Pure noise: the residual of 3 degrees of freedom exceeds the 99 % point in about 1 % of
 * fits, so σ is the point noise in about 99 %. Seeded normal draws (xorshift + Box-Muller). */
static uint32_t rng_state = 12345u;
static float uniform01(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return ((float)(rng_state >> 8) + 0.5f) / 16777216.0f;
}
static float normal(void)
{
    return sqrtf(-2.0f * logf(uniform01())) * cosf(6.2831853f * uniform01());
}

static void pure_noise_rarely_adds_misfit(void **state)
{
    (void)state;
    const float p = 0.01f;
    const int draws = 4000;
    int misfit = 0;
    for (int i = 0; i < draws; i++) {
        float ss = 0.0f;
        for (int k = 0; k < 3; k++) {
            float z = p * normal();
            ss += z * z;
        }
        float rms = sqrtf(ss / 12.0f); /* 3 degrees of freedom over 12 points */
        misfit += cal_predict_noise_ut(rms, 12, 9, p) > footing(p, 12, 9) * 1.0001f;
    }
    assert_true(misfit >= draws / 250);    /* ≥ 0.4 % */
    assert_true(misfit <= draws / 50);     /* ≤ 2 % */
}

/* PLANE_POINTS with references: 2.5 × σ × sqrt(p/n + 1), p = 5 terms (4 for 4 points). */
static void deviation_figure(void **state)
{
    (void)state;
    const float s0 = 0.03f;
    float rms8 = s0 * sqrtf(3.0f / 8.0f);
    assert_float_equal(cal_plane_deviation_predict_max_deg(rms8, 8, s0),
                       CAL_PREDICT_MAX_FACTOR * s0 * sqrtf(5.0f / 8.0f + 1.0f), 1e-6f);
    /* A residual twice the 99 % point: the misfit is in the figure. */
    float big = s0 * 4.0f;
    float fig = cal_plane_deviation_predict_max_deg(big * sqrtf(3.0f / 8.0f), 8, s0);
    assert_true(fig > CAL_PREDICT_MAX_FACTOR * 3.0f * s0 * sqrtf(5.0f / 8.0f + 1.0f));
    /* 5 points fit 5 terms exactly, 4 fit 4: nothing left to judge by. */
    assert_true(isnan(cal_plane_deviation_predict_max_deg(0.0f, 5, s0)));
    assert_true(isnan(cal_plane_deviation_predict_max_deg(0.0f, 4, s0)));
    assert_false(isnan(cal_plane_deviation_predict_max_deg(0.0f, 6, s0)));
}

/* PLANE_POINTS without references: the 2-D fit's 5 terms leave what the curve's B-E leave;
 * 0.01 µT of capture noise in a 20 µT horizontal field is 0.02865° of heading. */
static void plane_points_fit_term(void **state)
{
    (void)state;
    const float noise_ut = 0.01f, horiz_ut = 20.0f, s_deg = 0.01f / 20.0f * 57.29578f;
    float rms_ut = noise_ut * sqrtf(3.0f / 8.0f);
    assert_float_equal(cal_plane_points_fit_sigma_deg(rms_ut, 8, noise_ut, horiz_ut),
                       s_deg * sqrtf(5.0f / 8.0f + 1.0f), 1e-6f);
    assert_true(isnan(cal_plane_points_fit_sigma_deg(rms_ut, 8, 0.0f, horiz_ut)));
    assert_true(isnan(cal_plane_points_fit_sigma_deg(rms_ut, 8, noise_ut, 0.0f)));
}

/* Coverage of points: 8 points 45° apart miss nothing (the fit's p/n counts their spacing);
 * 8 points bunched into 90° (a 270° hole, 12.9° apart) miss 270 - 45 = 225°; and the figure
 * grows with the missing part only, as 1 / (1 - gap/360)². */
static void points_missing_gap(void **state)
{
    (void)state;
    assert_float_equal(cal_plane_points_missing_gap_deg(45.0f, 8), 0.0f, 0.0f);
    assert_float_equal(cal_plane_points_missing_gap_deg(30.0f, 8), 0.0f, 0.0f);
    assert_float_equal(cal_plane_points_missing_gap_deg(270.0f, 8), 225.0f, 1e-4f);
    assert_float_equal(cal_plane_points_missing_gap_deg(360.0f, 0), 360.0f, 0.0f);
    assert_float_equal(cal_plane_points_missing_gap_deg(360.0f, 1), 360.0f, 0.0f);
    mat3f_t w = {{{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    const float even = cal_plane_predict_max_deg(0.1f, &w, cal_plane_points_missing_gap_deg(45.0f, 8), 0, 0);
    assert_float_equal(even, CAL_PREDICT_MAX_FACTOR * 0.1f, 1e-5f);
    const float bunched = cal_plane_predict_max_deg(0.1f, &w, cal_plane_points_missing_gap_deg(270.0f, 8), 0, 0);
    assert_float_equal(bunched, CAL_PREDICT_MAX_FACTOR * 0.1f / (0.375f * 0.375f), 1e-4f);
}

/* The assumed part of a level figure is the rotation allowance; a fitted rotation has none. */
static void assumed_part(void **state)
{
    (void)state;
    mat3f_t w = {{{1.1f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    assert_float_equal(cal_plane_assumed_deg(&w, 0), 0.1f * CAL_PLANE_ROT_PER_ANISOTROPY * 57.29578f, 1e-4f);
    assert_float_equal(cal_plane_assumed_deg(&w, 1), 0.0f, 0.0f);
    /* The figure holds the assumed part: never below it. */
    assert_true(cal_plane_predict_max_deg(0.001f, &w, 0.0f, 0, 0) >= cal_plane_assumed_deg(&w, 0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(residual_like_noise_gives_point_noise),
        cmocka_unit_test(unknown_point_noise_keeps_residual),
        cmocka_unit_test(misfit_counts_beyond_noise),
        cmocka_unit_test(pure_noise_rarely_adds_misfit),
        cmocka_unit_test(deviation_figure),
        cmocka_unit_test(plane_points_fit_term),
        cmocka_unit_test(points_missing_gap),
        cmocka_unit_test(assumed_part),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
