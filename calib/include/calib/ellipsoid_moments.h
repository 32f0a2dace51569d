/*
 * ellipsoid_moments.h — what the space calibration used to take from retained points, from
 * the ellipsoid accumulator alone (O(1) memory, any number of samples).
 *
 * The accumulator's R factor holds every moment of the samples up to degree 4 (RᵀR = DᵀD,
 * D the rows φ(u_i), u = (m − c0)/s). For a correction (h, W) scaled to the field M,
 *     ρ_i² = |W(m_i − h)|²/M² = φ(u_i)·q(h, W)
 * with q linear in the quadratic form WᵀW (ellipsoid_moments_form), so
 *     Σ (ρ_i² − 1)² = ‖R·(q − e₁₀)‖²,  and ρ² − 1 = 2(ρ − 1) + O((ρ − 1)²):
 * the geometric residuals r_i = M(ρ_i − 1) (µT), their RMS, their Jacobian's normal matrix
 * JᵀJ (the prediction's input) and a Gauss-Newton refinement of (h, W) on them all come
 * from R, to first order in the residual (a few nT: exact to well below the noise).
 */
#ifndef CALIB_ELLIPSOID_MOMENTS_H
#define CALIB_ELLIPSOID_MOMENTS_H

#include "calib/cal_quality.h"
#include "calib/ellipsoid_fit.h"

/* Parameters, as in cal_predict.h: p[0..2] hard iron (µT); full model p[3..8] = W xx yy zz
 * xy xz yz; sphere p[3] = the common diagonal of W. */
#define ELLIPSOID_MOMENTS_MAX_P 9

/* RMS of |W(m_i − h)| − field_ut over the accumulated samples (µT), from the moments.
 * NAN without samples. O(10²). */
float ellipsoid_moments_residual_rms_ut(const struct ellipsoid_acc *acc, const struct ellipsoid_solution *sol);

/* JᵀJ (np × np row-major, np = 4 sphere or 9 full) of r_i = |W(m_i − h)| − M with respect
 * to the parameters above. Returns 0, or -1 for a degenerate solution. O(10²·np). */
int ellipsoid_moments_normal(const struct ellipsoid_acc *acc, const struct ellipsoid_solution *sol, int sphere,
                             float *jtj);

/* Gauss-Newton (Marquardt-damped) refinement of (h, W) on Σ (ρ_i² − 1)², field_ut kept:
 * the geometric refinement without the points. Full model (sphere = 0): 9 parameters,
 * natural_field_ut kept; sphere: h and the scale, W = (field/R)·I and natural_field_ut = R.
 * At most max_iter (<= 20) steps. Returns CAL_OK (sol updated when the cost went down),
 * INVALID_INPUT, NUMERICAL (not positive definite after the steps: sol unchanged). */
enum cal_reason ellipsoid_moments_refine(const struct ellipsoid_acc *acc, struct ellipsoid_solution *sol, int sphere,
                                         int max_iter);

#endif /* CALIB_ELLIPSOID_MOMENTS_H */
