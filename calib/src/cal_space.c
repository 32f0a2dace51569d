/* SPACE_* calibration pipeline: fit, refine, rotation, checks, quality, eq. 8 params. */
#include "calib/cal_space.h"
#include "calib/cal_coverage.h"
#include "calib/cal_rotation.h"

#include <math.h>
#include <stddef.h>

#define MAX_RETAINED CAL_POINT_BUFFER_MAX

void cal_space_options_default(struct cal_space_options *opt)
{
    opt->expected_field_ut = 0.0f;
    /* Soft iron legitimately scales the apparent field: gains 0.7-1.3 move the geometric
     * mean radius by up to 1/0.7 = +43 %; beyond 50 % it is a wrong field or wrong units. */
    opt->field_tol_pct = 50.0f;
    /* 2 % of M: ten times a good sensor's noise; above it the heading error of the fit
     * exceeds ~0.5° in a weak horizontal field. */
    opt->max_residual_pct = 2.0f;
    opt->min_points = 12;
    opt->recover_rotation = 1;
    opt->refine_iterations = 10;
    opt->rotation_mag_ut = NULL;
    opt->rotation_acc_g = NULL;
    opt->rotation_n = 0;
}

static enum cal_reason fail(struct cal_result *out, enum cal_reason why)
{
    onsite_params_identity(&out->params);
    out->quality.reason = why;
    return why;
}

enum cal_reason cal_space_solve(const struct ellipsoid_acc *acc, const vec3f_t *mag_ut,
                                const vec3f_t *acc_g, int n, const struct cal_space_options *opt,
                                struct cal_result *out)
{
    cal_quality_reset(&out->quality);
    out->hard_iron_ut = vec3f(0.0f, 0.0f, 0.0f);
    out->soft_w = mat3f_identity();
    out->rotation = mat3f_identity();
    struct cal_quality *q = &out->quality;
    q->points_used = acc->count;
    q->points_refined = n;
    q->spread_ratio = ellipsoid_acc_spread_ratio(acc);

    if (n < 0 || n > MAX_RETAINED || opt->min_points < ELLIPSOID_TERMS) {
        return fail(out, CAL_FAIL_INVALID_INPUT);
    }
    if (acc->count < opt->min_points || n < ELLIPSOID_TERMS) {
        return fail(out, CAL_FAIL_TOO_FEW_POINTS);
    }
    for (int i = 0; i < n; i++) {
        if (!vec3f_is_finite(mag_ut[i]) || !vec3f_is_finite(acc_g[i])) {
            return fail(out, CAL_FAIL_INVALID_INPUT);
        }
    }
    float expected = (opt->expected_field_ut > 0.0f && isfinite(opt->expected_field_ut))
                         ? opt->expected_field_ut
                         : 0.0f;
    struct ellipsoid_solution sol;
    enum cal_reason r = ellipsoid_fit_solve(acc, expected, &sol);
    if (r != CAL_OK) {
        return fail(out, r);
    }
    q->field_ut = sol.natural_field_ut;
    if (expected > 0.0f) {
        if (fabsf(sol.natural_field_ut / expected - 1.0f) * 100.0f > opt->field_tol_pct) {
            return fail(out, CAL_FAIL_FIELD_IMPLAUSIBLE);
        }
    } else if (!(sol.natural_field_ut >= CAL_FIELD_MIN_UT && sol.natural_field_ut <= CAL_FIELD_MAX_UT)) {
        return fail(out, CAL_FAIL_FIELD_IMPLAUSIBLE);
    }
    r = ellipsoid_fit_refine(&sol, mag_ut, n, opt->refine_iterations);
    if (r != CAL_OK) {
        return fail(out, r);
    }
    if (!(sol.axis_ratio <= ELLIPSOID_MAX_AXIS_RATIO)) {
        return fail(out, CAL_FAIL_SOFT_IRON_IMPLAUSIBLE);
    }
    q->field_ut = sol.field_ut;
    q->residual_rms_ut = ellipsoid_residual_rms_ut(&sol, mag_ut, n);
    q->residual_pct = 100.0f * q->residual_rms_ut / sol.field_ut;

    q->coverage_pct = cal_sphere_coverage_corrected_pct(&sol.w, sol.hard_iron_ut, mag_ut, n);
    if (!(q->residual_pct <= opt->max_residual_pct)) {
        return fail(out, CAL_FAIL_RESIDUAL_TOO_LARGE);
    }

    mat3f_t rot = mat3f_identity();
    float sin_dip = NAN;
    const int separate = (opt->rotation_mag_ut != NULL && opt->rotation_acc_g != NULL);
    int rotation_done = 0;
    if (opt->recover_rotation && (!separate || opt->rotation_n >= CAL_ROTATION_MIN_POINTS)) {
        struct cal_rotation_result rr;
        r = separate ? cal_rotation_solve(&sol.w, sol.hard_iron_ut, opt->rotation_mag_ut, opt->rotation_acc_g,
                                          opt->rotation_n, 8, &rr)
                     : cal_rotation_solve(&sol.w, sol.hard_iron_ut, mag_ut, acc_g, n, 8, &rr);
        if (r != CAL_OK && !separate) {
            return fail(out, r);
        }
        if (r == CAL_OK) {
            rot = rr.r;
            sin_dip = rr.sin_dip;
            q->dip_deg = rr.dip_deg;
            q->rotation_observed = (rr.observed_axes == 3);
            rotation_done = 1;
        }
    }
    if (!rotation_done) {
        /* Dip for the quality figure only: mean angle between gravity and field. */
        float s = 0.0f;
        for (int i = 0; i < n; i++) {
            vec3f_t b = mat3f_mul_vec(&sol.w, vec3f_sub(mag_ut[i], sol.hard_iron_ut));
            float nb = vec3f_norm(b), ng = vec3f_norm(acc_g[i]);
            if (nb > 0.0f && ng > 0.0f) {
                s += vec3f_dot(b, acc_g[i]) / (nb * ng);
            }
        }
        sin_dip = s / (float)n;
        q->dip_deg = asinf(fminf(fmaxf(sin_dip, -1.0f), 1.0f)) * 57.29577951308232f;
    }
    float horiz = sol.field_ut * sqrtf(fmaxf(1.0f - sin_dip * sin_dip, 1e-4f));
    q->heading_error_deg = cal_predicted_heading_error_deg(
        q->residual_rms_ut, n, rotation_done ? 12 : 9, horiz);

    out->hard_iron_ut = sol.hard_iron_ut;
    out->soft_w = sol.w;
    out->rotation = rot;
    mat3f_t a = mat3f_mul(&rot, &sol.w);
    onsite_params_from_hard_soft(&out->params, &a, sol.hard_iron_ut);
    if (!onsite_params_valid(&out->params)) {
        return fail(out, CAL_FAIL_NUMERICAL);
    }
    q->reason = CAL_OK;
    return CAL_OK;
}
