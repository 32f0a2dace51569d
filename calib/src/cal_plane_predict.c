/* Reported heading error of the plane modes (cal_plane_predict.h). */
#include "calib/cal_plane_predict.h"
#include "calib/angles.h"
#include "calib/attitude.h"
#include "calib/cal_coverage.h"
#include "calib/cal_plane.h"
#include "calib/cal_predict.h"
#include "calib/cal_quality.h"

#include <math.h>

float cal_plane_rotation_term_deg(const mat3f_t *w)
{
    /* Eigenvalues of the symmetric part of the horizontal block. */
    float a = w->m[0][0], d = w->m[1][1], b = 0.5f * (w->m[0][1] + w->m[1][0]);
    float mean = 0.5f * (a + d), half = hypotf(0.5f * (a - d), b);
    float lo = mean - half, hi = mean + half;
    if (!(lo > 0.0f) || !isfinite(hi)) {
        return NAN;
    }
    return CAL_PLANE_ROT_PER_ANISOTROPY * (hi / lo - 1.0f) * DEG_PER_RAD;
}

float cal_plane_assumed_deg(const mat3f_t *w, int rotation_fitted)
{
    return rotation_fitted ? 0.0f : cal_plane_rotation_term_deg(w);
}

float cal_plane_predict_max_deg(float sigma_deg, const mat3f_t *w, float max_gap_deg, int rotation_fitted,
                                int deck)
{
    float rot = cal_plane_assumed_deg(w, rotation_fitted);
    if (!isfinite(sigma_deg) || !isfinite(rot)) {
        return NAN;
    }
    float g = fminf(fmaxf(max_gap_deg, 0.0f), 300.0f) / 360.0f;
    float factor = deck ? CAL_PLANE_DECK_MAX_FACTOR : CAL_PREDICT_MAX_FACTOR;
    float fit = factor * sigma_deg / ((1.0f - g) * (1.0f - g));
    return sqrtf(fit * fit + rot * rot);
}

float cal_plane_points_fit_sigma_deg(float residual_rms_ut, int n, float point_noise_ut, float horiz_ut)
{
    if (!(horiz_ut > 0.0f) || !(point_noise_ut > 0.0f)) {
        return NAN;
    }
    const float k = DEG_PER_RAD / horiz_ut;
    return cal_plane_deviation_predict_max_deg(k * residual_rms_ut, n, k * point_noise_ut) / CAL_PREDICT_MAX_FACTOR;
}

float cal_plane_heading_gap_deg(const struct onsite_params *p, const vec3f_t *mag_ut, const vec3f_t *acc_g, int n)
{
    vec3f_t level[CAL_POINT_BUFFER_MAX];
    n = (n > CAL_POINT_BUFFER_MAX) ? CAL_POINT_BUFFER_MAX : n;
    if (n < 2) {
        return 360.0f;
    }
    for (int i = 0; i < n; i++) {
        struct attitude att;
        attitude_compute(acc_g[i], onsite_apply(p, mag_ut[i]), &att);
        level[i] = att.level_mag;
    }
    struct ellipse_solution ident = {0.0f, 0.0f, {{1.0f, 0.0f}, {0.0f, 1.0f}}, 1.0f, 1.0f, 0.0f};
    float gap = 360.0f;
    (void)cal_plane_coverage_pct(&ident, level, n, &gap);
    return gap;
}

float cal_plane_points_missing_gap_deg(float gap_deg, int n)
{
    return (n < 2) ? gap_deg : fmaxf(gap_deg - 360.0f / (float)n, 0.0f);
}

float cal_plane_deviation_predict_max_deg(float rms_deg, int n, float point_noise_deg)
{
    const int np = (n >= 5) ? 5 : 4;
    if (n <= np || !isfinite(rms_deg)) {
        return NAN;
    }
    /* σ of one heading: the points' own noise, with a misfit only where the residual
     * shows one (cal_predict_noise_ut returns it on the residual's footing). */
    float r = cal_predict_noise_ut(rms_deg, n, np, point_noise_deg);
    float sigma = r * sqrtf((float)n / (float)(n - np));
    /* The curve's error, mean over headings np/n of σ² (the hat matrix's trace), and the
     * reading's own noise, σ² again. */
    return CAL_PREDICT_MAX_FACTOR * sigma * sqrtf((float)np / (float)n + 1.0f);
}

float cal_plane_reading_sigma_deg(float noise_ut, float horiz_ut, float samples_per_reading)
{
    if (!(horiz_ut > 0.0f) || !(noise_ut >= 0.0f) || !isfinite(noise_ut) || !(samples_per_reading >= 1.0f) ||
        !isfinite(samples_per_reading)) {
        return NAN;
    }
    /* Per-axis noise σ moves the direction of a field of magnitude H by σ/H rad (its
     * tangential component); the reading's mean of n samples by σ/(H·√n). */
    return DEG_PER_RAD * noise_ut / (horiz_ut * sqrtf(samples_per_reading));
}
