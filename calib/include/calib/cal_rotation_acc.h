/*
 * cal_rotation_acc.h — the dip-invariant rotation step from every sample, in O(1) memory.
 *
 * Per sample i (factory-corrected field m_i, unit gravity g_i) the dip residual is
 *     r_i = g_iᵀ·R·W·(m_i − h)/M − sin(dip).
 * Once W, h are known it is linear in the products g⊗m and g: with m = c0 + s0·u,
 *     g_iᵀ·X·W·(m_i − h) = Σ_jk (s0·(XW)_jk)·g_j·u_k + Σ_j (XW(c0 − h))_j·g_j,
 * so r_i = w(R)·z_i − sin(dip) with z_i = [g⊗u (9), g (3)] and w linear in R. sin(dip) is
 * free, so it is eliminated by centring: Σ r² = ‖T·w‖² with TᵀT the scatter of z about its
 * mean (Welford rows folded into a 12-column Givens triangle: no squared condition
 * number, 78 + 12 floats whatever the number of samples). The Gauss-Newton of
 * cal_rotation.h then runs on ‖T·w(R·exp[δ]×)‖² without the samples.
 *
 * Every sample is used as it is (no averages over blocks in which the board turns: the
 * mean of rotated vectors does not keep the dip). Hand-held linear acceleration enters each
 * residual as zero-mean noise; samples whose |a| is off 1 g by more than
 * CAL_ROTATION_ACC_GATE_G are skipped, and the solve reports the standard error of the
 * rotation so the caller can refuse a tilt that is too disturbed to use.
 */
#ifndef CALIB_CAL_ROTATION_ACC_H
#define CALIB_CAL_ROTATION_ACC_H

#include "calib/cal_quality.h"
#include "calib/cal_rotation.h"
#include "calib/vec3.h"

#define CAL_ROTATION_ACC_TERMS 12
/* Static points (SPACE_POINTS): z also carries u (3 more columns), so that an accelerometer
 * offset b known only at the solve can be taken out: (a − b)ᵀ·X·W·(m − h) differs from
 * aᵀ·X·W·(m − h) by a term linear in u and a constant; and the quadratic terms of u (6
 * more), so that the radial noise of each point is taken out too: the residual is
 * gᵀ·X·W·(m − h)/M − sin(dip)·ρ with ρ = |W(m − h)|/M ≈ (1 + ρ²)/2, and ρ² is quadratic
 * in u (ellipsoid_moments.h). Without it the radial noise enters × sin(dip), tan²(dip)
 * times the tangential noise's share at high dip (a few points cannot average it). */
#define CAL_ROTATION_ACC_TERMS_STATIC 21
#define CAL_ROTATION_ACC_PACKED (CAL_ROTATION_ACC_TERMS * (CAL_ROTATION_ACC_TERMS + 1) / 2)
#define CAL_ROTATION_ACC_STATIC_PACKED \
    (CAL_ROTATION_ACC_TERMS_STATIC * (CAL_ROTATION_ACC_TERMS_STATIC + 1) / 2)
/* A sample with ||a| − 1 g| beyond this is a jolt, not gravity. */
#define CAL_ROTATION_ACC_GATE_G 0.05f
/* Batch length for the long-run variance (1 s at 50 Hz). */
#define CAL_ROTATION_ACC_BATCH 50

/* What both forms keep besides their triangle and means (the first member of each, so
 * that the solve can take either through a pointer to it). */
struct cal_rotation_acc_head {
    int terms;                       /* 12, or 21 for static points */
    int static_points;               /* 1: a is a static mean, used as it is (not normalised) */
    vec3f_t centre_ut;               /* c0: the first sample unless set */
    float scale_ut;                  /* s0 */
    int count;                       /* samples folded in */
    int skipped;                     /* samples refused by the |a| gate */
    int centre_set;
    /* |a| − 1 of the folded samples (sum, sum of squares) and of consecutive batches of
     * CAL_ROTATION_ACC_BATCH samples (running batch sum, count; sum and sum of squares of
     * the batch means). The batch means give the long-run variance of the disturbance
     * (batch-means method): n_eff = n·var(sample)/(B·var(batch mean)). Disturbances that
     * average out within a batch (periodic sway) keep n_eff ≈ n; slowly wandering ones
     * (a hand drifting) count as fewer independent samples. */
    float dev_sum, dev_sq;
    float batch_sum;
    int batch_n, batches;
    float batch_mean_sum, batch_mean_sq;
};

/* The continuous form (SPACE_ROTATION, the rolling deck): 12 columns, 424 B. */
struct cal_rotation_acc {
    struct cal_rotation_acc_head h;
    float r[CAL_ROTATION_ACC_PACKED]; /* packed triangle, RᵀR = scatter of z */
    float mean[CAL_ROTATION_ACC_TERMS];
};

/* The static form (SPACE_POINTS): 21 columns, 1 072 B. Only the solve needs it: the
 * session keeps the points (at most CAL_SPACE_POINTS_MAX) and folds them in at END. */
struct cal_rotation_acc_static {
    struct cal_rotation_acc_head h;
    float r[CAL_ROTATION_ACC_STATIC_PACKED];
    float mean[CAL_ROTATION_ACC_TERMS_STATIC];
};

/* Empty accumulator; field_scale_ut <= 0: ELLIPSOID_DEFAULT_SCALE_UT. O(1). */
void cal_rotation_acc_init(struct cal_rotation_acc *acc, float field_scale_ut);

/* Empty accumulator for static points (SPACE_POINTS means: one sample per point): gravity
 * is not normalised (a static mean is 1 g long, after the offset), and u is carried so
 * that cal_rotation_acc_solve_acc_offset can remove an accelerometer offset. O(1). */
void cal_rotation_acc_static_init(struct cal_rotation_acc_static *acc, float field_scale_ut);
/* Fold one sample (factory-corrected mag µT, accelerometer g, same instant). O(12²)
 * flops, 12 square roots. Returns CAL_OK (folded or skipped by the gate), or
 * CAL_FAIL_INVALID_INPUT (non-finite or zero vector; unchanged). */
enum cal_reason cal_rotation_acc_add(struct cal_rotation_acc *acc, vec3f_t mag_ut, vec3f_t acc_g);
/* The same for the static form: O(21²) flops, 21 square roots. */
enum cal_reason cal_rotation_acc_static_add(struct cal_rotation_acc_static *acc, vec3f_t mag_ut, vec3f_t acc_g);

/* The rotation R (and dip) for the ellipsoid solution (w, h, field_ut) from the
 * accumulated moments: Gauss-Newton on the three small angles, stepping only along
 * observed axes as cal_rotation_solve does; at most max_iter (<= 10) steps. Also sets
 * out->residual_rms (RMS dip residual, ~ rad of tilt). *std_err_deg (may be NULL): the
 * 1-σ error of the worst observed axis, with the sample count reduced for the time
 * correlation of the disturbance (see dev_* above).
 * Returns CAL_OK, TOO_FEW_POINTS (count < 12), NUMERICAL (non-convergence, rotation above
 * CAL_ROTATION_MAX_DEG: out->r identity). Stack < 400 B. */
enum cal_reason cal_rotation_acc_solve(const struct cal_rotation_acc *acc, const mat3f_t *w, vec3f_t h,
                                       float field_ut, int max_iter, struct cal_rotation_result *out,
                                       float *std_err_deg);

/* The same for either form, through its head (&acc.h of a struct cal_rotation_acc or
 * cal_rotation_acc_static), with gravity a − acc_offset_g (static accumulators only; a
 * continuous one requires a zero offset: INVALID_INPUT otherwise). The standard error
 * carries the residual's degrees of freedom (n/(n − 4): 4 unknowns). */
enum cal_reason cal_rotation_acc_solve_acc_offset(const struct cal_rotation_acc_head *acc, const mat3f_t *w, vec3f_t h,
                                                  float field_ut, vec3f_t acc_offset_g, int max_iter,
                                                  struct cal_rotation_result *out, float *std_err_deg);
#endif /* CALIB_CAL_ROTATION_ACC_H */
