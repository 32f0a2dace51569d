/*
 * cal_ellipse.h — 2-D conic fit of the horizontal field (PLANE_* modes), the planar
 * counterpart of ellipsoid_fit.h: homogeneous 6-term fit
 *     φ(u)·v = 0,  φ = [x², 2xy, y², 2x, 2y, 1],  u = (p − c0)/s,  ||v|| = 1,
 * (5 degrees of freedom: the "5-term conic"), accumulated by Givens QR (21 floats), solved
 * by the smallest right singular vector. Result: 2-D hard iron h2 and the symmetric 2x2
 * correction W2 with |W2(p − h2)| = radius (the geometric-mean radius, det W2 = 1).
 */
#ifndef CALIB_CAL_ELLIPSE_H
#define CALIB_CAL_ELLIPSE_H

#include "calib/cal_quality.h"

#define ELLIPSE_TERMS 6
#define ELLIPSE_R_PACKED (ELLIPSE_TERMS * (ELLIPSE_TERMS + 1) / 2)
/* Axis ratio of W2 beyond this = SOFT_IRON_IMPLAUSIBLE (as ELLIPSOID_MAX_AXIS_RATIO). */
#define ELLIPSE_MAX_AXIS_RATIO 3.0f

struct ellipse_acc {
    float r[ELLIPSE_R_PACKED];
    float centre_x_ut, centre_y_ut;   /* c0: the first sample */
    float scale_ut;
    int count;
};

struct ellipse_solution {
    float hard_x_ut, hard_y_ut;   /* h2 */
    float w[2][2];                /* symmetric, det 1 */
    float radius_ut;              /* horizontal field magnitude seen through W2 */
    float axis_ratio;
    float sigma_ratio;
};

/* Empty accumulator; field_scale_ut <= 0 or NAN selects the default scale. O(1). */
void ellipse_acc_init(struct ellipse_acc *acc, float field_scale_ut);

/* Fold in one horizontal sample (levelled Mx2, My2 in µT). O(40) flops. Returns CAL_OK or
 * CAL_FAIL_INVALID_INPUT (non-finite/absurd; accumulator unchanged). */
enum cal_reason ellipse_acc_add(struct ellipse_acc *acc, float x_ut, float y_ut);

/* Solve. O(10^4) flops, stack ~400 B. Returns CAL_OK or TOO_FEW_POINTS (< 5 samples),
 * POOR_COVERAGE (null space not unique: samples on too short an arc), NOT_ELLIPSOID
 * (hyperbola/parabola/line pair), SOFT_IRON_IMPLAUSIBLE, NUMERICAL. *out is written when
 * the fit produced an ellipse (CAL_OK or SOFT_IRON_IMPLAUSIBLE). */
enum cal_reason ellipse_fit_solve(const struct ellipse_acc *acc, struct ellipse_solution *out);

#endif /* CALIB_CAL_ELLIPSE_H */
