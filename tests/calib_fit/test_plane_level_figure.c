/* Issue 10 part 2: the level plane figure's measured terms. The fit's term of a level turn
 * counts every sample of the ellipse moments (white noise: independent samples), checked
 * against a Monte-Carlo of the 2-D fit itself; one reading's own noise (the reading term)
 * against its closed form. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "calib/cal_ellipse.h"
#include "calib/cal_plane_predict.h"
#include "calib/cal_quality.h"

#define DEG 57.29577951308232
#define PI 3.14159265358979323846

/* xorshift64* and Box-Muller: a deterministic white Gaussian for the Monte-Carlo. */
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double uniform01(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return ((double)((rng_state * 2685821657736338717ull) >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void)
{
    return sqrt(-2.0 * log(uniform01())) * cos(2.0 * PI * uniform01());
}

/* The field a symmetric soft iron s and hard iron h make of a horizontal field hf at
 * heading psi (rad; eq. 3: the field turns the other way). */
static void field_at(const double s[2][2], const double h[2], double hf, double psi, double *x, double *y)
{
    const double bx = hf * cos(psi), by = -hf * sin(psi);
    *x = s[0][0] * bx + s[0][1] * by + h[0];
    *y = s[1][0] * bx + s[1][1] * by + h[1];
}

static void reading_term_closed_form(void **state)
{
    (void)state;
    /* 0.2 µT per axis across 20 µT: 0.01 rad a sample; a 50-sample reading √50 less. */
    assert_float_equal(cal_plane_reading_sigma_deg(0.2f, 20.0f, 50.0f), (float)(0.01 * DEG / sqrt(50.0)), 1e-5f);
    assert_float_equal(cal_plane_reading_sigma_deg(0.2f, 20.0f, 1.0f), (float)(0.01 * DEG), 1e-5f);
    assert_true(isnan(cal_plane_reading_sigma_deg(0.2f, 0.0f, 50.0f)));
    assert_true(isnan(cal_plane_reading_sigma_deg(0.2f, 20.0f, 0.5f)));
    assert_true(isnan(cal_plane_reading_sigma_deg(NAN, 20.0f, 50.0f)));
    assert_true(isnan(cal_plane_reading_sigma_deg(0.2f, 20.0f, NAN)));
}

/* A full level turn of n samples with white noise: the 2-D fit's RMS heading error over
 * headings, over many turns, against the figure's fit term (σ/H·√(5/n), from the
 * residual). The old count (64 retained points) is √(n/64) too high. */
static void fit_term_counts_every_sample(void **state)
{
    (void)state;
    const int n = 1200, trials = 60, headings = 36;
    const double sigma = 0.2, hf = 25.0;
    const double s[2][2] = {{1.04, 0.03}, {0.03, 0.95}}, h[2] = {12.0, -7.0};
    double sum_sq = 0.0, fig_sum = 0.0;
    for (int t = 0; t < trials; t++) {
        struct ellipse_acc acc;
        ellipse_acc_init(&acc, 0.0f);
        const double phase = 2.0 * PI * uniform01();
        for (int i = 0; i < n; i++) {
            double x, y;
            field_at(s, h, hf, phase + 2.0 * PI * (double)i / (double)n, &x, &y);
            assert_int_equal(ellipse_acc_add(&acc, (float)(x + sigma * gauss()), (float)(y + sigma * gauss())),
                             CAL_OK);
        }
        struct ellipse_solution sol;
        assert_int_equal(ellipse_fit_solve(&acc, &sol), CAL_OK);
        for (int k = 0; k < headings; k++) {
            const double psi = 2.0 * PI * (double)k / (double)headings;
            double x, y;
            field_at(s, h, hf, psi, &x, &y);
            const double dx = x - sol.hard_x_ut, dy = y - sol.hard_y_ut;
            const double cx = sol.w[0][0] * dx + sol.w[0][1] * dy, cy = sol.w[1][0] * dx + sol.w[1][1] * dy;
            double e = -atan2(cy, cx) - psi;
            e = atan2(sin(e), cos(e));
            sum_sq += e * e;
        }
        /* The figure's term from what the solve reports (its residual over the samples). */
        const float resid = (float)(sigma * sqrt((double)(n - 5) / (double)n));
        fig_sum += cal_heading_error_from_residual_deg(resid, n, 5, 5, sol.radius_ut);
    }
    const double rms_deg = DEG * sqrt(sum_sq / (double)(trials * headings));
    const double fig_deg = fig_sum / trials;
    print_message("level turn, %d samples: fit RMS heading error %.4f deg, figure's fit term %.4f deg\n", n,
                  rms_deg, fig_deg);
    assert_true(fig_deg >= 0.7 * rms_deg && fig_deg <= 1.4 * rms_deg);
    /* The old count is far off: the figure would be √(1200/64) ≈ 4.3 times too high. */
    const double old_deg = cal_heading_error_from_residual_deg((float)sigma, 64, 5, 5, (float)hf);
    assert_true(old_deg > 3.0 * rms_deg);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reading_term_closed_form),
        cmocka_unit_test(fit_term_counts_every_sample),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
