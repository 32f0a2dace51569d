/*
 * cal_acc_offset.h — the accelerometer offsets left after the factory correction, estimated
 * on site from static, varied attitudes (SPACE_POINTS means), in O(1) memory.
 *
 * At rest the corrected gravity has unit length: |a_i − b| = 1 g, with a_i the
 * factory-corrected sensor-frame mean of point i and b the offset left (sensor frame, g).
 * The residual r_i = |a_i − b|² − 1 = s_i − 2·a_iᵀb + |b|² (s_i = |a_i|² − 1, ≈ 2× the
 * length error in g) is minimised by Gauss-Newton; every sum it needs is a moment of the
 * points up to degree 4 (n, Σa, Σaaᵀ, Σa·s, Σs, Σs²): 15 floats, whatever the number of
 * points.
 *
 * Geometry: the offset along a direction is seen only through gravity components along it,
 * so the normal matrix Σ(a − b)(a − b)ᵀ (uncentred) must have a large enough smallest
 * eigenvalue. Points all near level see only the vertical offset: then "not estimated".
 * The length is fixed at 1 g (the factory gain calibration defines it): a free radius
 * would need the gravity directions' centred scatter to span, i.e. much more tilting.
 */
#ifndef CALIB_CAL_ACC_OFFSET_H
#define CALIB_CAL_ACC_OFFSET_H

#include "calib/vec3.h"

/* Fewest points the estimate is attempted with. */
#define CAL_ACC_OFFSET_MIN_POINTS 6
/* Smallest eigenvalue of (1/n)·Σ ĝĝᵀ required: 0.05 is an RMS gravity component of 13°
 * along the weakest axis (12 points tilted ±20° about both axes pass; a level set gives 0). */
#define CAL_ACC_OFFSET_MIN_SPAN 0.05f
/* Largest 1-σ error (g) of the weakest axis for the estimate to be used: 0.2 mg is a tilt
 * error of 0.011°, 0.05° of heading at 76° dip. */
#define CAL_ACC_OFFSET_MAX_STD_ERR_G 0.0002f
/* An offset beyond this (g) is not a factory remnant (wrong factory record, points not
 * static): not estimated. */
#define CAL_ACC_OFFSET_MAX_G 0.02f
/* RMS length error (g) beyond which the points are not static or the gain is off. */
#define CAL_ACC_OFFSET_MAX_RESIDUAL_G 0.003f

struct cal_acc_offset_acc {
    int n;
    float sum_a[3];
    float sum_aa[6];   /* xx yy zz xy xz yz */
    float sum_as[3];
    float sum_s;
    float sum_ss;
};

enum cal_acc_offset_status {
    CAL_ACC_OFFSET_ESTIMATED = 0,
    CAL_ACC_OFFSET_TOO_FEW,       /* fewer than CAL_ACC_OFFSET_MIN_POINTS */
    CAL_ACC_OFFSET_NARROW,        /* gravity directions do not span (coverage test) */
    CAL_ACC_OFFSET_UNCERTAIN,     /* standard error above the limit */
    CAL_ACC_OFFSET_IMPLAUSIBLE,   /* offset or residual beyond the limits, or no convergence */
};

struct cal_acc_offset_result {
    enum cal_acc_offset_status status;
    vec3f_t offset_sensor_g; /* b, sensor frame: corrected = a − b (zero unless ESTIMATED) */
    float span;            /* smallest eigenvalue of (1/n)·Σ(a − b)(a − b)ᵀ */
    float std_err_g;       /* 1-σ error of b along the weakest axis */
    float residual_rms_g;  /* RMS of |a_i − b| − 1 */
};

/* Empty accumulator. O(1). */
void cal_acc_offset_init(struct cal_acc_offset_acc *acc);
/* Fold one static point (factory-corrected accelerometer mean, g). Non-finite or absurd
 * (|a| outside 0.5-1.5 g) points are ignored; returns 0 folded, -1 ignored. O(1). */
int cal_acc_offset_add(struct cal_acc_offset_acc *acc, vec3f_t acc_g);
/* Estimate b. noise_floor_g: known 1-σ noise of one point's length (≥ 0; the residual of
 * few points underestimates it). O(1): 4 Gauss-Newton steps on 3x3 systems, one 3x3
 * eigen-solve. Always fills *out; out->offset_sensor_g is zero unless ESTIMATED. */
void cal_acc_offset_solve(const struct cal_acc_offset_acc *acc, float noise_floor_g,
                          struct cal_acc_offset_result *out);

#endif /* CALIB_CAL_ACC_OFFSET_H */
