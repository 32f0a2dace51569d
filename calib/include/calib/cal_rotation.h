/*
 * cal_rotation.h — the rotation the field-magnitude fit cannot see (A = R·W).
 *
 * |W(m − h)| = M holds for any rotation R applied after W, so the ellipsoid fit leaves R
 * free. The accelerometer fixes it through the dip invariant: for every attitude, the angle
 * between gravity and the true field is the same,
 *     g_i · R b_i / |b_i| = sin(dip),   b_i = W(m_i − h),  g_i = unit accelerometer,
 * (gravity-positive accel, Z down: a northern-hemisphere field points down, dip > 0).
 * A Gauss-Newton over R = R0·exp([δ]x) (3 small angles) and s = sin(dip) (1) solves it.
 *
 * Observability: d r_i / d δ = (b_i × R^T g_i)/|b_i|, which is the body-frame magnetic
 * EAST direction scaled by cos(dip). A rotation about axis a is invisible when a is
 * perpendicular to every point's east direction, i.e. when the east directions of all
 * points lie in one plane. For level points at any headings east stays horizontal, so the
 * rotation about the vertical (= a heading offset) is unobservable while tilt errors are
 * observable; with attitudes spread in pitch and roll all three axes are observed.
 * Unobserved directions are left untouched (pseudo-inverse step) and reported.
 */
#ifndef CALIB_CAL_ROTATION_H
#define CALIB_CAL_ROTATION_H

#include "calib/cal_quality.h"
#include "calib/vec3.h"

/* A rotation axis counts as observed when its marginal information per point, relative to
 * cos²(dip), is above this (isotropic attitudes give 1/3; level-only gives ~0 about Z). */
#define CAL_ROTATION_MIN_INFO 0.03f
/* Rotation larger than this is not a sensor/soft-iron residual but a fit failure. */
#define CAL_ROTATION_MAX_DEG 10.0f

/* Rotation axes the data determine: eigenvalues (3) of the per-point angle information at
 * or above CAL_ROTATION_MIN_INFO. O(1). */
int cal_rotation_observed_axes(const float *eig);

struct cal_rotation_result {
    mat3f_t r;            /* rotation to apply after W (identity where unobserved) */
    float sin_dip;        /* fitted sin(dip) */
    float dip_deg;
    float info_min;       /* smallest normalised marginal information of the 3 angles */
    float info_max;
    int observed_axes;    /* how many of the 3 rotation axes were observed (0..3) */
    float residual_rms;   /* RMS of the dip residuals (dimensionless, ~ radians) */
    float angle_deg;      /* size of the recovered rotation */
};

/* No rotation recovered: identity, unknown dip and residual, nothing observed (what both
 * solvers report before they know better). */
void cal_rotation_result_reset(struct cal_rotation_result *out);

/* Recover R and the dip from n points: field m[i] corrected as b_i = W(m_i − h) (w NULL:
 * identity, h ignored; any units) and accelerometer acc[i] (any units, gravity-positive).
 * At most max_iter Gauss-Newton steps (<= 10 used). O(max_iter · n · 80) flops, stack
 * ~500 B (the corrected points are recomputed, not stored).
 * Returns CAL_OK (out filled; rotation applied only along observed axes), TOO_FEW_POINTS
 * (n < 4), INVALID_INPUT (non-finite or zero vector), NUMERICAL (non-convergence or a
 * rotation above CAL_ROTATION_MAX_DEG: out->r is identity). */
enum cal_reason cal_rotation_solve(const mat3f_t *w, vec3f_t h, const vec3f_t *m,
                                   const vec3f_t *acc, int n, int max_iter,
                                   struct cal_rotation_result *out);

/* The same with gravity taken as acc[i] − acc_offset_g (the on-site accelerometer offset,
 * cal_acc_offset.h); cal_rotation_solve is this with a zero offset. */
enum cal_reason cal_rotation_solve_acc_offset(const mat3f_t *w, vec3f_t h, const vec3f_t *m, const vec3f_t *acc,
                                              vec3f_t acc_offset_g, int n, int max_iter,
                                              struct cal_rotation_result *out);

/* Rotation matrix exp([w]x) of a rotation vector w (rad). O(1). */
mat3f_t cal_rotation_from_vector(vec3f_t w_rad);

#endif /* CALIB_CAL_ROTATION_H */
