/*
 * cal_space.h — the SPACE_POINTS / SPACE_ROTATION solve: ellipsoid fit, geometric
 * refinement, dip-invariant rotation recovery, plausibility checks, quality figures, and
 * the result in the seed's eq. 8 form (struct onsite_params: A = R·W, c = −A·h).
 *
 * Typical session (the firmware owns the state, calib/ owns the math):
 *     ellipsoid_acc_init(&acc, expected_field_or_0);
 *     cal_point_buffer_init(&buf);
 *     per averaged point (SPACE_POINTS): ellipsoid_acc_add(&acc, m); cal_point_buffer_append(...)
 *     per sample (SPACE_ROTATION):       ellipsoid_acc_add(&acc, m); cal_point_buffer_offer(...)
 *     cal_space_solve(&acc, buf.mag_ut, buf.acc_g, buf.n, &opt, &result);
 */
#ifndef CALIB_CAL_SPACE_H
#define CALIB_CAL_SPACE_H

#include "calib/cal_predict.h"
#include "calib/cal_quality.h"
#include "calib/cal_rotation_acc.h"
#include "calib/ellipsoid_fit.h"
#include "calib/onsite_correction.h"
#include "calib/vec3.h"

struct cal_space_options {
    float expected_field_ut;   /* > 0: known local field (WMM/user); else unknown */
    float field_tol_pct;       /* natural radius within expected ± this, default 50 */
    float max_residual_pct;    /* RMS residual limit in % of M, default 2 */
    int min_points;            /* accumulated samples needed: 12 SPACE_POINTS (ICD), 10 min */
    int recover_rotation;      /* 1: run the dip-invariant rotation recovery (default) */
    int refine_iterations;     /* LM iterations, default 10 */
    /* Points for the rotation step when they differ from the refinement points (e.g. only
     * the moments a hand-held board was not accelerating); NULL: the refinement points.
     * With fewer than CAL_ROTATION_MIN_POINTS of them the rotation is left unobserved
     * (identity, quality.rotation_observed = 0) instead of failing the solve. */
    /* Known noise of one retained point (µT, per axis), e.g. the standard error of a 1 s
     * capture; 0 when unknown. The predicted heading error uses the larger of this and the
     * residual's estimate (with 12 points and 9 terms the residual has 3 degrees of freedom
     * and alone is a poor estimate of the noise). */
    float point_noise_ut;
    /* A solve whose predicted heading error exceeds this (deg, 1-σ RMS) is refused with
     * POOR_COVERAGE when the geometry is the cause (the prediction is more than
     * CAL_MAX_GEOMETRY_DILUTION times one reading's noise-limited heading error σ/H): the
     * attitudes do not pin the correction and more of them would. A large prediction that
     * is the noise's own (weak horizontal field, noisy sensor) is reported, not refused:
     * nothing the operator does would improve it. Default CAL_MAX_PREDICTED_ERROR_DEG. */
    float max_predicted_error_deg;
    const vec3f_t *rotation_mag_ut;
    const vec3f_t *rotation_acc_g;
    int rotation_n;
    /* Continuous modes: the rotation step from every sample's moments (cal_rotation_acc.h)
     * instead of points; takes precedence over rotation_mag_ut/acc_g. The rotation is
     * used only when the tilt is usable: RMS dip residual (linear acceleration, ~rad) at
     * most CAL_ROTATION_MAX_RESIDUAL and a standard error of the weakest observed axis at
     * most CAL_ROTATION_MAX_STD_ERR_DEG; otherwise it is left unobserved (NOROT). */
    const struct cal_rotation_acc *rotation_acc;
    /* On-site accelerometer offset (g, sensor frame, cal_acc_offset.h) subtracted from the
     * points' gravity in the rotation step and the dip; zero when not estimated. Its 1-σ
     * error (weakest axis, g) enters the reported heading error as tilt error × tan(dip). */
    vec3f_t acc_offset_g;
    float acc_offset_std_err_g;
};

/* Limits of a usable tilt for the rotation step (continuous modes). 0.03 ≈ 1.7° RMS of
 * tilt error: ~30 mg RMS of linear acceleration across gravity, several times what a
 * steady hand does. The standard error limit: beyond 0.5° the estimate is no better than
 * leaving the rotation out (the rotations soft iron and misalignment leave are 0.5-3°). */
#define CAL_ROTATION_MAX_RESIDUAL 0.03f
#define CAL_ROTATION_MAX_STD_ERR_DEG 0.5f

/* The full (soft-iron) model is used only when its residual RMS is at most the sphere
 * model's divided by this: otherwise the 5 extra terms are fitting noise. */
#define CAL_SOFT_IRON_MIN_GAIN 2.0f

#define CAL_MAX_PREDICTED_ERROR_DEG 1.0f
/* Well-spread points give a prediction of about sqrt(p/N)·σ/H (≈ 0.9 σ/H for 12 points);
 * five times that is a geometry that leaves most of the correction to chance. */
#define CAL_MAX_GEOMETRY_DILUTION 5.0f

/* Fewest separate rotation points the rotation step is attempted with. */
#define CAL_ROTATION_MIN_POINTS 8

/* Unknown field range (worldwide 22-65 µT with margin) when no expected field is given. */
#define CAL_FIELD_MIN_UT 15.0f
#define CAL_FIELD_MAX_UT 80.0f

struct cal_result {
    struct onsite_params params;   /* A = R·W, c = −A·h, in the frame of the points given: valid on CAL_OK only */
    vec3f_t hard_iron_ut;          /* h */
    mat3f_t soft_w;                /* W (symmetric) */
    mat3f_t rotation;              /* R (identity when not recovered) */
    struct cal_quality quality;    /* quality.reason == CAL_OK on success */
};

/* Defaults as documented in struct cal_space_options, min_points 12. O(1). */
void cal_space_options_default(struct cal_space_options *opt);

/* Solve a space calibration. Two models are fitted from the same data, the full ellipsoid
 * (hard iron + symmetric soft iron) and the sphere (hard iron + scale); the full one is
 * used when it is determined and reduces the residual RMS at least CAL_SOFT_IRON_MIN_GAIN
 * times, else the sphere (quality.hard_iron_only = 1). acc: every sample folded in; mag_ut/acc_g: the n retained
 * points (n <= CAL_POINT_BUFFER_MAX = 64) used for refinement, residuals, coverage and rotation.
 * O(acc solve + refine_iterations · n · 150) flops; stack < 2 KB; no other memory.
 * Returns out->quality.reason: CAL_OK, or TOO_FEW_POINTS (acc->count < min_points or
 * n < 10), COPLANAR, POOR_COVERAGE (null space not unique), NOT_ELLIPSOID,
 * SOFT_IRON_IMPLAUSIBLE, FIELD_IMPLAUSIBLE, RESIDUAL_TOO_LARGE, INVALID_INPUT (bad
 * option or non-finite point), NUMERICAL. On failure out->params is identity and the
 * quality fields computed so far are kept (for the report). */
enum cal_reason cal_space_solve(const struct ellipsoid_acc *acc, const vec3f_t *mag_ut,
                                const vec3f_t *acc_g, int n, const struct cal_space_options *opt,
                                struct cal_result *out);

/* The solve in stages, for a caller that spreads it over main-loop passes (the firmware's
 * cal_solve_job.c); cal_space_solve() is exactly this sequence, so both give the same
 * result bit for bit:
 *     r = cal_space_stage_begin(&w, acc, mag_ut, acc_g, n, opt, out);   (input checks)
 *     cal_space_stage_full_solve(&w);                 (10-term algebraic fit, field check)
 *     while (cal_space_stage_full_refine(&w)) {}      (one LM iteration per call)
 *     cal_space_stage_sphere(&w);                     (sphere fit and its refinement)
 *     r = cal_space_stage_select(&w);                 (model choice, residual, coverage)
 *     r = cal_space_stage_rotation(&w);               (rotation step, dip)
 *     cal_space_stage_predict_begin(&w);              (covariance)
 *     while (cal_space_stage_predict(&w, k)) {}       (k of the 36 test attitudes per call)
 *     r = cal_space_stage_finish(&w);                 (prediction checks, eq. 8 params)
 * A stage returning other than CAL_OK ends the solve with that reason (out is set as
 * cal_space_solve() sets it). The inputs (acc, points, opt, out) must stay in place and
 * unchanged until the end. struct cal_space_work: ~900 B. */
struct cal_space_work {
    const struct ellipsoid_acc *acc;
    const vec3f_t *mag_ut, *acc_g;
    int n;
    const struct cal_space_options *opt;
    struct cal_result *out;
    float expected;
    struct ellipsoid_solution full, sphere, sol;
    enum cal_reason r_full, r_sphere;
    int use_sphere;
    struct ellipsoid_refine_state refine;
    mat3f_t rot;
    float sin_dip, rot_se_deg, noise_ut;
    int rotation_done;
    int predict_ok;
    struct cal_predict_state predict;
};
/* Shared by the points and the moments solve (cal_space_moments.h): a failed result
 * (identity parameters, the reason) and the field-strength check (within the expected ±
 * opt->field_tol_pct, or the worldwide range when none is expected). */
enum cal_reason cal_space_fail(struct cal_result *out, enum cal_reason why);
/* A result started on acc: quality reset, identity hard/soft iron and rotation, and the
 * points used and their spread taken from acc. */
void cal_space_result_begin(struct cal_result *out, const struct ellipsoid_acc *acc);
enum cal_reason cal_space_check_field(float natural_ut, float expected_ut, const struct cal_space_options *opt);
/* The model choice of both solves: CAL_OK with *use_sphere (soft iron kept only when it
 * halves the sphere's residual; the sphere when the full model failed recoverably), or the
 * full model's reason to fail with (q->field_ut set for a field or soft-iron failure). */
enum cal_reason cal_space_choose_model(enum cal_reason r_full, enum cal_reason r_sphere, float rms_full,
                                       float rms_sphere, float full_natural_field_ut, struct cal_quality *q,
                                       int *use_sphere);

enum cal_reason cal_space_stage_begin(struct cal_space_work *w, const struct ellipsoid_acc *acc, const vec3f_t *mag_ut,
                                      const vec3f_t *acc_g, int n, const struct cal_space_options *opt,
                                      struct cal_result *out);
void cal_space_stage_full_solve(struct cal_space_work *w);
int cal_space_stage_full_refine(struct cal_space_work *w);
void cal_space_stage_sphere(struct cal_space_work *w);
enum cal_reason cal_space_stage_select(struct cal_space_work *w);
enum cal_reason cal_space_stage_rotation(struct cal_space_work *w);
void cal_space_stage_predict_begin(struct cal_space_work *w);
int cal_space_stage_predict(struct cal_space_work *w, int max_attitudes);
enum cal_reason cal_space_stage_finish(struct cal_space_work *w);

#endif /* CALIB_CAL_SPACE_H */
