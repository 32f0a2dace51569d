/* SPACE_* calibration from the accumulators alone (cal_space_moments.h). */
#include "calib/cal_space_moments.h"
#include "calib/angles.h"
#include "calib/cal_predict.h"
#include "calib/ellipsoid_moments.h"
#include "calib/trig.h"

#include <math.h>
#include <stddef.h>

#define CAL_MOMENTS_REFINE_MAX_ITER 3
#define CAL_PREDICT_MAX_SAMPLES 200

/* A model fit in two parts (two job steps): the algebraic solve and its field check ... */
static enum cal_reason fit_start(const struct ellipsoid_acc *acc, float expected, const struct cal_space_options *opt,
                                 int sphere, struct ellipsoid_solution *sol)
{
    enum cal_reason r = sphere ? ellipsoid_fit_solve_sphere(acc, expected, sol) : ellipsoid_fit_solve(acc, expected, sol);
    if (r == CAL_OK) {
        r = cal_space_check_field(sol->natural_field_ut, expected, opt);
    }
    return r;
}

/* ... then the refinement on the moments and its checks (r: the start's reason). */
static enum cal_reason fit_refine(const struct ellipsoid_acc *acc, float expected, const struct cal_space_options *opt,
                                  int sphere, struct ellipsoid_solution *sol, enum cal_reason r)
{
    if (r == CAL_OK) {
        /* Gauss-Newton from the algebraic start converges in a few steps (the problem is
         * nearly linear there); more only costs instructions. */
        int iters = opt->refine_iterations < CAL_MOMENTS_REFINE_MAX_ITER ? opt->refine_iterations
                                                                         : CAL_MOMENTS_REFINE_MAX_ITER;
        r = ellipsoid_moments_refine(acc, sol, sphere, iters);
    }
    if (r == CAL_OK && sphere) {
        r = cal_space_check_field(sol->natural_field_ut, expected, opt);
    }
    if (r == CAL_OK && !sphere && !(sol->axis_ratio <= ELLIPSOID_MAX_AXIS_RATIO)) {
        r = CAL_FAIL_SOFT_IRON_IMPLAUSIBLE;
    }
    return r;
}

enum cal_reason cal_space_moments_stage_begin(struct cal_space_moments_work *w, const struct ellipsoid_acc *acc,
                                              const struct cal_rotation_acc_head *rot,
                                              const struct cal_space_options *opt, float coverage_pct,
                                              struct cal_result *out)
{
    w->acc = acc;
    w->rot_acc = rot;
    w->opt = opt;
    w->out = out;
    w->rot = mat3f_identity();
    w->rot_se_deg = 0.0f;
    w->rotation_done = 0;
    w->predict_ok = 0;
    w->expected = (opt->expected_field_ut > 0.0f && isfinite(opt->expected_field_ut)) ? opt->expected_field_ut : 0.0f;
    cal_space_result_begin(out, acc);
    struct cal_quality *q = &out->quality;
    q->points_refined = 0;
    q->coverage_pct = coverage_pct;

    if (opt->min_points < ELLIPSOID_TERMS || !vec3f_is_finite(opt->acc_offset_g)) {
        return cal_space_fail(out, CAL_FAIL_INVALID_INPUT);
    }
    if (acc->count < opt->min_points) {
        return cal_space_fail(out, CAL_FAIL_TOO_FEW_POINTS);
    }
    return CAL_OK;
}

void cal_space_moments_stage_full(struct cal_space_moments_work *w)
{
    w->r_full = fit_start(w->acc, w->expected, w->opt, 0, &w->full);
}

void cal_space_moments_stage_full_refine(struct cal_space_moments_work *w)
{
    w->r_full = fit_refine(w->acc, w->expected, w->opt, 0, &w->full, w->r_full);
    w->rms_full = (w->r_full == CAL_OK) ? ellipsoid_moments_residual_rms_ut(w->acc, &w->full) : INFINITY;
}

void cal_space_moments_stage_sphere(struct cal_space_moments_work *w)
{
    w->r_sphere = fit_start(w->acc, w->expected, w->opt, 1, &w->sphere);
}

void cal_space_moments_stage_sphere_refine(struct cal_space_moments_work *w)
{
    w->r_sphere = fit_refine(w->acc, w->expected, w->opt, 1, &w->sphere, w->r_sphere);
    w->rms_sphere = (w->r_sphere == CAL_OK) ? ellipsoid_moments_residual_rms_ut(w->acc, &w->sphere) : INFINITY;
}

enum cal_reason cal_space_moments_stage_select(struct cal_space_moments_work *w)
{
    struct cal_result *out = w->out;
    struct cal_quality *q = &out->quality;
    const enum cal_reason r_full = w->r_full, r_sphere = w->r_sphere;
    /* Parsimony, as cal_space_solve: soft iron only when it halves what the sphere leaves. */
    int use_sphere;
    enum cal_reason r = cal_space_choose_model(r_full, r_sphere, w->rms_full, w->rms_sphere,
                                               w->full.natural_field_ut, q, &use_sphere);
    if (r != CAL_OK) {
        return cal_space_fail(out, r);
    }
    w->use_sphere = use_sphere;
    w->sol = use_sphere ? w->sphere : w->full;
    q->hard_iron_only = use_sphere;
    q->field_ut = w->sol.field_ut;
    q->residual_rms_ut = use_sphere ? w->rms_sphere : w->rms_full;
    q->residual_pct = 100.0f * q->residual_rms_ut / w->sol.field_ut;
    if (!(q->residual_pct <= w->opt->max_residual_pct)) {
        return cal_space_fail(out, (use_sphere && r_full != CAL_OK) ? r_full : CAL_FAIL_RESIDUAL_TOO_LARGE);
    }
    return CAL_OK;
}

void cal_space_moments_stage_rotation(struct cal_space_moments_work *w)
{
    /* Rotation from the g⊗m moments (gravity less the on-site accelerometer offset). */
    struct cal_quality *q = &w->out->quality;
    const struct cal_rotation_acc_head *rot_acc = w->rot_acc;
    const struct ellipsoid_solution *sol = &w->sol;
    if (rot_acc != NULL) {
        vec3f_t b = rot_acc->static_points ? w->opt->acc_offset_g : vec3f(0.0f, 0.0f, 0.0f);
        struct cal_rotation_result rr;
        float se_deg = INFINITY;
        enum cal_reason r = cal_rotation_acc_solve_acc_offset(rot_acc, &sol->w, sol->hard_iron_ut, sol->field_ut, b, 8,
                                                              &rr, &se_deg);
        if (w->opt->recover_rotation && r == CAL_OK && se_deg <= CAL_ROTATION_MAX_STD_ERR_DEG &&
            rr.residual_rms <= CAL_ROTATION_MAX_RESIDUAL) {
            w->rot_se_deg = se_deg;
            w->rot = rr.r;
            q->dip_deg = rr.dip_deg;
            q->rotation_observed = (rr.observed_axes == 3);
            w->rotation_done = 1;
        } else {
            /* Dip for the figures only: the start of the rotation step (R = I). */
            struct cal_rotation_result r0;
            if (cal_rotation_acc_solve_acc_offset(rot_acc, &sol->w, sol->hard_iron_ut, sol->field_ut, b, 0, &r0,
                                                  NULL) == CAL_OK) {
                q->dip_deg = r0.dip_deg;
            }
        }
    }
}

void cal_space_moments_stage_predict_begin(struct cal_space_moments_work *w)
{
    const struct cal_quality *q = &w->out->quality;
    const struct cal_space_options *opt = w->opt;
    const int sphere = w->use_sphere;
    w->dip_for_error = isfinite(q->dip_deg) ? q->dip_deg : 0.0f;
    /* The noise behind the covariance: the points' own noise, plus a misfit only where the
     * residual shows one (cal_predict_noise_ut). */
    float noise_ut = cal_predict_noise_ut(q->residual_rms_ut, w->acc->count, sphere ? 4 : 9, opt->point_noise_ut);
    w->noise_ut = noise_ut;
    /* Heading error (1 σ) from the moments' covariance (or the residual-only fallback at
     * the finish). */
    float jtj[ELLIPSOID_MOMENTS_MAX_P * ELLIPSOID_MOMENTS_MAX_P];
    w->predict_ok = 0;
    if (ellipsoid_moments_normal(w->acc, &w->sol, sphere, jtj) != 0) {
        return;
    }
    /* Information of at most CAL_PREDICT_MAX_SAMPLES samples: what a continuous fit leaves
     * does not average down as 1/√n over many hundreds of samples (consecutive samples
     * share the hand's motion and the field's small non-uniformity). 200: the measured
     * max / reported figure of random tumbles is centred near 0.9 (uncapped 1.5, 64 0.5;
     * tools/prediction_distribution.py, docs/benchmarks.md). */
    int n = w->acc->count;
    if (n > CAL_PREDICT_MAX_SAMPLES) {
        const int np = sphere ? 4 : 9;
        float k = (float)CAL_PREDICT_MAX_SAMPLES / (float)n;
        for (int i = 0; i < np * np; i++) {
            jtj[i] *= k;
        }
        n = CAL_PREDICT_MAX_SAMPLES;
    }
    w->predict_ok = (cal_predict_space_begin_from_normal(&w->predict, &w->sol, jtj, n, noise_ut, w->dip_for_error,
                                                         sphere) == 0);
}

int cal_space_moments_stage_predict(struct cal_space_moments_work *w, int max_attitudes)
{
    return w->predict_ok && cal_predict_space_iterate(&w->predict, max_attitudes);
}

enum cal_reason cal_space_moments_stage_finish(struct cal_space_moments_work *w)
{
    struct cal_result *out = w->out;
    struct cal_quality *q = &out->quality;
    const struct cal_space_options *opt = w->opt;
    const struct ellipsoid_solution *sol = &w->sol;
    const int use_sphere = w->use_sphere;
    const float dip_for_error = w->dip_for_error, noise_ut = w->noise_ut;
    q->heading_error_deg = w->predict_ok ? cal_predict_space_finish(&w->predict) : NAN;
    if (!isfinite(q->heading_error_deg)) {
        float horiz = sol->field_ut * trig_cosf(dip_for_error * RAD_PER_DEG);
        q->heading_error_deg = cal_heading_error_from_residual_deg(
            q->residual_rms_ut, w->acc->count, 9, (use_sphere ? 4 : 9) + (w->rotation_done ? 3 : 0), horiz);
    }
    float horiz_ut = sol->field_ut * trig_cosf(dip_for_error * RAD_PER_DEG);
    float noise_deg = (horiz_ut > 0.0f) ? DEG_PER_RAD * noise_ut / horiz_ut : INFINITY;
    if (q->heading_error_deg > opt->max_predicted_error_deg &&
        q->heading_error_deg > CAL_MAX_GEOMETRY_DILUTION * noise_deg) {
        return cal_space_fail(out, CAL_FAIL_POOR_COVERAGE);
    }
    float cos_dip = fmaxf(trig_cosf(dip_for_error * RAD_PER_DEG), 0.1f);
    float rot_term = w->rot_se_deg / cos_dip;
    float acc_term = (opt->acc_offset_std_err_g > 0.0f && isfinite(opt->acc_offset_std_err_g))
                         ? DEG_PER_RAD * opt->acc_offset_std_err_g * sqrtf(fmaxf(1.0f - cos_dip * cos_dip, 0.0f)) / cos_dip
                         : 0.0f;
    q->heading_error_max_deg = CAL_PREDICT_MAX_FACTOR * sqrtf(q->heading_error_deg * q->heading_error_deg +
                                                              rot_term * rot_term + acc_term * acc_term);
    out->hard_iron_ut = sol->hard_iron_ut;
    out->soft_w = sol->w;
    out->rotation = w->rot;
    mat3f_t a = mat3f_mul(&w->rot, &sol->w);
    onsite_params_from_hard_soft(&out->params, &a, sol->hard_iron_ut);
    if (!onsite_params_valid(&out->params)) {
        return cal_space_fail(out, CAL_FAIL_NUMERICAL);
    }
    q->reason = CAL_OK;
    return CAL_OK;
}

enum cal_reason cal_space_solve_moments(const struct ellipsoid_acc *acc, const struct cal_rotation_acc_head *rot_acc,
                                        const struct cal_space_options *opt, float coverage_pct,
                                        struct cal_result *out)
{
    struct cal_space_moments_work w;
    enum cal_reason r = cal_space_moments_stage_begin(&w, acc, rot_acc, opt, coverage_pct, out);
    if (r != CAL_OK) {
        return r;
    }
    cal_space_moments_stage_full(&w);
    cal_space_moments_stage_full_refine(&w);
    cal_space_moments_stage_sphere(&w);
    cal_space_moments_stage_sphere_refine(&w);
    r = cal_space_moments_stage_select(&w);
    if (r != CAL_OK) {
        return r;
    }
    cal_space_moments_stage_rotation(&w);
    cal_space_moments_stage_predict_begin(&w);
    while (cal_space_moments_stage_predict(&w, 36)) {
    }
    return cal_space_moments_stage_finish(&w);
}
