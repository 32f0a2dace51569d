/* SPACE_* calibration pipeline: fit, refine, rotation, checks, quality, eq. 8 params. */
#include "calib/cal_space.h"
#include "calib/cal_coverage.h"
#include "calib/cal_predict.h"
#include "calib/cal_rotation.h"
#include "calib/angles.h"

#include <math.h>
#include <stddef.h>
#include "calib/trig.h"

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
    opt->point_noise_ut = 0.0f;
    opt->max_predicted_error_deg = CAL_MAX_PREDICTED_ERROR_DEG;
    opt->rotation_mag_ut = NULL;
    opt->rotation_acc_g = NULL;
    opt->rotation_n = 0;
    opt->rotation_acc = NULL;
    opt->acc_offset_g = vec3f(0.0f, 0.0f, 0.0f);
    opt->acc_offset_std_err_g = 0.0f;
}

enum cal_reason cal_space_fail(struct cal_result *out, enum cal_reason why)
{
    onsite_params_identity(&out->params);
    out->quality.reason = why;
    return why;
}

void cal_space_result_begin(struct cal_result *out, const struct ellipsoid_acc *acc)
{
    cal_quality_reset(&out->quality);
    out->hard_iron_ut = vec3f(0.0f, 0.0f, 0.0f);
    out->soft_w = mat3f_identity();
    out->rotation = mat3f_identity();
    out->quality.points_used = acc->count;
    out->quality.spread_ratio = ellipsoid_acc_spread_ratio(acc);
}

/* Field strength within the expected ± tolerance, or the worldwide range. */
enum cal_reason cal_space_check_field(float natural_ut, float expected_ut, const struct cal_space_options *opt)
{
    if (expected_ut > 0.0f) {
        return (fabsf(natural_ut / expected_ut - 1.0f) * 100.0f > opt->field_tol_pct) ? CAL_FAIL_FIELD_IMPLAUSIBLE
                                                                                    : CAL_OK;
    }
    return (natural_ut >= CAL_FIELD_MIN_UT && natural_ut <= CAL_FIELD_MAX_UT) ? CAL_OK : CAL_FAIL_FIELD_IMPLAUSIBLE;
}

/* Parsimony: the soft-iron terms are kept only when they explain at least half of what
 * the sphere leaves (rms ≤ rms_sphere / 2); below that they are fitting noise or a
 * non-uniform field, and the sphere is the more accurate of the two. When the full
 * model cannot be determined (too little of the sphere covered), the sphere still can. */
enum cal_reason cal_space_choose_model(enum cal_reason r_full, enum cal_reason r_sphere, float rms_full,
                                       float rms_sphere, float full_natural_field_ut, struct cal_quality *q,
                                       int *use_sphere)
{
    if (r_full == CAL_OK) {
        *use_sphere = (r_sphere == CAL_OK) && !(rms_full * CAL_SOFT_IRON_MIN_GAIN <= rms_sphere);
        return CAL_OK;
    }
    int recoverable = (r_full == CAL_FAIL_POOR_COVERAGE || r_full == CAL_FAIL_NOT_ELLIPSOID ||
                       r_full == CAL_FAIL_SOFT_IRON_IMPLAUSIBLE);
    if (!recoverable || r_sphere != CAL_OK) {
        if (r_full == CAL_FAIL_FIELD_IMPLAUSIBLE || r_full == CAL_FAIL_SOFT_IRON_IMPLAUSIBLE) {
            q->field_ut = full_natural_field_ut;
        }
        return r_full;
    }
    *use_sphere = 1;
    return CAL_OK;
}

/* ---- the solve in stages (cal_space.h): cal_space_solve() is their sequence ---- */

enum cal_reason cal_space_stage_begin(struct cal_space_work *w, const struct ellipsoid_acc *acc, const vec3f_t *mag_ut,
                                      const vec3f_t *acc_g, int n, const struct cal_space_options *opt,
                                      struct cal_result *out)
{
    w->acc = acc;
    w->mag_ut = mag_ut;
    w->acc_g = acc_g;
    w->n = n;
    w->opt = opt;
    w->out = out;
    cal_space_result_begin(out, acc);
    struct cal_quality *q = &out->quality;
    q->points_refined = n;

    if (n < 0 || n > MAX_RETAINED || opt->min_points < ELLIPSOID_TERMS) {
        return cal_space_fail(out, CAL_FAIL_INVALID_INPUT);
    }
    if (acc->count < opt->min_points || n < ELLIPSOID_TERMS) {
        return cal_space_fail(out, CAL_FAIL_TOO_FEW_POINTS);
    }
    for (int i = 0; i < n; i++) {
        if (!vec3f_is_finite(mag_ut[i]) || !vec3f_is_finite(acc_g[i])) {
            return cal_space_fail(out, CAL_FAIL_INVALID_INPUT);
        }
    }
    w->expected = (opt->expected_field_ut > 0.0f && isfinite(opt->expected_field_ut))
                      ? opt->expected_field_ut
                      : 0.0f;
    return CAL_OK;
}

/* Two models from the same accumulator: the full ellipsoid (9 terms: hard iron and
 * symmetric soft iron) and the sphere (4: hard iron and scale). The full one: algebraic
 * solve, field check, then the refinement (one LM iteration per cal_space_stage_full_refine). */
void cal_space_stage_full_solve(struct cal_space_work *w)
{
    enum cal_reason r = ellipsoid_fit_solve(w->acc, w->expected, &w->full);
    if (r == CAL_OK) {
        r = cal_space_check_field(w->full.natural_field_ut, w->expected, w->opt);
    }
    if (r == CAL_OK) {
        r = ellipsoid_fit_refine_begin(&w->refine, &w->full, w->mag_ut, w->n, w->opt->refine_iterations);
    }
    w->r_full = r;
}

int cal_space_stage_full_refine(struct cal_space_work *w)
{
    if (w->r_full != CAL_OK) {
        return 0;
    }
    if (ellipsoid_fit_refine_iterate(&w->refine, w->mag_ut, w->n)) {
        return 1;
    }
    enum cal_reason r = ellipsoid_fit_refine_finish(&w->refine, &w->full);
    if (r == CAL_OK && !(w->full.axis_ratio <= ELLIPSOID_MAX_AXIS_RATIO)) {
        r = CAL_FAIL_SOFT_IRON_IMPLAUSIBLE;
    }
    w->r_full = r;
    return 0;
}

void cal_space_stage_sphere(struct cal_space_work *w)
{
    struct ellipsoid_solution *sol = &w->sphere;
    enum cal_reason r = ellipsoid_fit_solve_sphere(w->acc, w->expected, sol);
    if (r == CAL_OK) {
        r = cal_space_check_field(sol->natural_field_ut, w->expected, w->opt);
    }
    if (r == CAL_OK) {
        r = ellipsoid_fit_refine_sphere(sol, w->mag_ut, w->n, w->opt->refine_iterations);
    }
    if (r == CAL_OK) {
        r = cal_space_check_field(sol->natural_field_ut, w->expected, w->opt);
    }
    w->r_sphere = r;
}

enum cal_reason cal_space_stage_select(struct cal_space_work *w)
{
    const vec3f_t *mag_ut = w->mag_ut;
    const int n = w->n;
    struct cal_result *out = w->out;
    struct cal_quality *q = &out->quality;
    const enum cal_reason r_full = w->r_full, r_sphere = w->r_sphere;
    float rms_full = (r_full == CAL_OK) ? ellipsoid_residual_rms_ut(&w->full, mag_ut, n) : INFINITY;
    float rms_sphere = (r_sphere == CAL_OK) ? ellipsoid_residual_rms_ut(&w->sphere, mag_ut, n) : INFINITY;
    int use_sphere;
    enum cal_reason r = cal_space_choose_model(r_full, r_sphere, rms_full, rms_sphere, w->full.natural_field_ut, q,
                                               &use_sphere);
    if (r != CAL_OK) {
        return cal_space_fail(out, r);
    }
    w->use_sphere = use_sphere;
    w->sol = use_sphere ? w->sphere : w->full;
    const struct ellipsoid_solution *sol = &w->sol;
    q->hard_iron_only = use_sphere;
    q->field_ut = sol->field_ut;
    q->residual_rms_ut = use_sphere ? rms_sphere : rms_full;
    q->residual_pct = 100.0f * q->residual_rms_ut / sol->field_ut;

    q->coverage_pct = cal_sphere_coverage_corrected_pct(&sol->w, sol->hard_iron_ut, mag_ut, n);
    if (!(q->residual_pct <= w->opt->max_residual_pct)) {
        /* A sphere standing in for a failed full fit that does not fit either: the full
         * fit's reason (e.g. NOT_ELLIPSOID) says more than "residual too large". */
        return cal_space_fail(out, (use_sphere && r_full != CAL_OK) ? r_full : CAL_FAIL_RESIDUAL_TOO_LARGE);
    }
    return CAL_OK;
}

enum cal_reason cal_space_stage_rotation(struct cal_space_work *w)
{
    const vec3f_t *mag_ut = w->mag_ut, *acc_g = w->acc_g;
    const int n = w->n;
    const struct cal_space_options *opt = w->opt;
    struct cal_result *out = w->out;
    struct cal_quality *q = &out->quality;
    const struct ellipsoid_solution sol = w->sol;
    mat3f_t rot = mat3f_identity();
    float sin_dip = NAN;
    const int separate = (opt->rotation_mag_ut != NULL && opt->rotation_acc_g != NULL);
    int rotation_done = 0;
    float rot_se_deg = 0.0f;   /* 1-σ error of the rotation step (weakest observed axis) */
    if (opt->recover_rotation && opt->rotation_acc != NULL) {
        struct cal_rotation_result rr;
        float se_deg = INFINITY;
        enum cal_reason r = cal_rotation_acc_solve(opt->rotation_acc, &sol.w, sol.hard_iron_ut, sol.field_ut, 8, &rr,
                                                   &se_deg);
        if (r == CAL_OK && se_deg <= CAL_ROTATION_MAX_STD_ERR_DEG && rr.residual_rms <= CAL_ROTATION_MAX_RESIDUAL) {
            rot_se_deg = se_deg;
            rot = rr.r;
            sin_dip = rr.sin_dip;
            q->dip_deg = rr.dip_deg;
            q->rotation_observed = (rr.observed_axes == 3);
            rotation_done = 1;
        }
    } else if (opt->recover_rotation && (!separate || opt->rotation_n >= CAL_ROTATION_MIN_POINTS)) {
        struct cal_rotation_result rr;
        enum cal_reason r = separate ? cal_rotation_solve(&sol.w, sol.hard_iron_ut, opt->rotation_mag_ut, opt->rotation_acc_g,
                                          opt->rotation_n, 8, &rr)
                     : cal_rotation_solve_acc_offset(&sol.w, sol.hard_iron_ut, mag_ut, acc_g, opt->acc_offset_g, n, 8,
                                                     &rr);
        if (r != CAL_OK && !separate) {
            return cal_space_fail(out, r);
        }
        if (r == CAL_OK) {
            int rn = separate ? opt->rotation_n : n;
            float cos2 = fmaxf(1.0f - rr.sin_dip * rr.sin_dip, 1e-4f);
            /* The residual of rn points with 4 fitted unknowns, unbiased; the rotation's
             * standard error along its weakest observed axis. */
            float rms = rr.residual_rms * sqrtf((float)rn / fmaxf((float)rn - 4.0f, 1.0f));
            float info = fmaxf(rr.info_min, CAL_ROTATION_MIN_INFO);
            rot_se_deg = DEG_PER_RAD * rms / sqrtf((float)rn * cos2 * info);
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
            vec3f_t g = vec3f_sub(acc_g[i], opt->acc_offset_g);
            float nb = vec3f_norm(b), ng = vec3f_norm(g);
            if (nb > 0.0f && ng > 0.0f) {
                s += vec3f_dot(b, g) / (nb * ng);
            }
        }
        sin_dip = s / (float)n;
        q->dip_deg = asinf(fminf(fmaxf(sin_dip, -1.0f), 1.0f)) * DEG_PER_RAD;
    }
    w->rot = rot;
    w->sin_dip = sin_dip;
    w->rotation_done = rotation_done;
    w->rot_se_deg = rot_se_deg;
    return CAL_OK;
}

/* Expected heading error from the fit's own covariance (cal_predict.h); where that is not
 * defined, the residual-only estimate (in cal_space_stage_finish). */
void cal_space_stage_predict_begin(struct cal_space_work *w)
{
    const struct cal_space_options *opt = w->opt;
    const struct cal_quality *q = &w->out->quality;
    /* The known per-point noise, plus a misfit only where the residual shows one. */
    float noise_ut = cal_predict_noise_ut(q->residual_rms_ut, w->n, w->use_sphere ? 4 : 9, opt->point_noise_ut);
    w->noise_ut = noise_ut;
    w->predict_ok = cal_predict_space_begin(&w->predict, &w->sol, w->mag_ut, w->n, noise_ut, q->dip_deg,
                                            w->use_sphere) == 0;
}

int cal_space_stage_predict(struct cal_space_work *w, int max_attitudes)
{
    return w->predict_ok && cal_predict_space_iterate(&w->predict, max_attitudes);
}

enum cal_reason cal_space_stage_finish(struct cal_space_work *w)
{
    const struct cal_space_options *opt = w->opt;
    struct cal_result *out = w->out;
    struct cal_quality *q = &out->quality;
    const struct ellipsoid_solution sol = w->sol;
    const int use_sphere = w->use_sphere, rotation_done = w->rotation_done, n = w->n;
    const float sin_dip = w->sin_dip, rot_se_deg = w->rot_se_deg, noise_ut = w->noise_ut;
    const mat3f_t rot = w->rot;
    q->heading_error_deg = w->predict_ok ? cal_predict_space_finish(&w->predict) : NAN;
    if (!isfinite(q->heading_error_deg)) {
        float horiz = sol.field_ut * sqrtf(fmaxf(1.0f - sin_dip * sin_dip, 1e-4f));
        /* The magnitude fit absorbs 9 degrees of freedom of the residuals. */
        q->heading_error_deg = cal_heading_error_from_residual_deg(
            q->residual_rms_ut, n, 9, (use_sphere ? 4 : 9) + (rotation_done ? 3 : 0), horiz);
    }

    float horiz_ut = sol.field_ut * trig_cosf(q->dip_deg * RAD_PER_DEG);
    float noise_deg = (horiz_ut > 0.0f) ? DEG_PER_RAD * noise_ut / horiz_ut : INFINITY;
    if (q->heading_error_deg > opt->max_predicted_error_deg &&
        q->heading_error_deg > CAL_MAX_GEOMETRY_DILUTION * noise_deg) {
        /* Fits the points, but the points do not pin it: refuse rather than mislead. */
        return cal_space_fail(out, CAL_FAIL_POOR_COVERAGE);
    }

    /* Reported: the largest error expected over attitudes. The rotation step's error moves
     * the heading by about δ/cos(dip) (a tilt-axis error mixes the vertical field in). */
    float cos_dip = fmaxf(trig_cosf(q->dip_deg * RAD_PER_DEG), 0.1f);
    float rot_term = rot_se_deg / cos_dip;
    /* The accelerometer offset's error tilts the level frame: × tan(dip) in heading. */
    float acc_term = (opt->acc_offset_std_err_g > 0.0f && isfinite(opt->acc_offset_std_err_g))
                         ? DEG_PER_RAD * opt->acc_offset_std_err_g * sqrtf(fmaxf(1.0f - cos_dip * cos_dip, 0.0f)) / cos_dip
                         : 0.0f;
    q->heading_error_max_deg = CAL_PREDICT_MAX_FACTOR * sqrtf(q->heading_error_deg * q->heading_error_deg +
                                                              rot_term * rot_term + acc_term * acc_term);

    out->hard_iron_ut = sol.hard_iron_ut;
    out->soft_w = sol.w;
    out->rotation = rot;
    mat3f_t a = mat3f_mul(&rot, &sol.w);
    onsite_params_from_hard_soft(&out->params, &a, sol.hard_iron_ut);
    if (!onsite_params_valid(&out->params)) {
        return cal_space_fail(out, CAL_FAIL_NUMERICAL);
    }
    q->reason = CAL_OK;
    return CAL_OK;
}

enum cal_reason cal_space_solve(const struct ellipsoid_acc *acc, const vec3f_t *mag_ut,
                                const vec3f_t *acc_g, int n, const struct cal_space_options *opt,
                                struct cal_result *out)
{
    struct cal_space_work w;
    enum cal_reason r = cal_space_stage_begin(&w, acc, mag_ut, acc_g, n, opt, out);
    if (r != CAL_OK) {
        return r;
    }
    cal_space_stage_full_solve(&w);
    while (cal_space_stage_full_refine(&w)) {
    }
    cal_space_stage_sphere(&w);
    r = cal_space_stage_select(&w);
    if (r == CAL_OK) {
        r = cal_space_stage_rotation(&w);
    }
    if (r == CAL_OK) {
        cal_space_stage_predict_begin(&w);
        while (cal_space_stage_predict(&w, 36)) {
        }
        r = cal_space_stage_finish(&w);
    }
    return r;
}
