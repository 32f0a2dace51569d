/*
 * cal_predict.h — the heading error a space calibration should be expected to leave, from
 * its parameter covariance rather than from the residual alone.
 *
 * The residual RMS says how well the points lie on the fitted surface; it does not say how
 * well the points pin the surface down. Twelve points all within ±30° of level fit their
 * ellipsoid to a few nT and still leave a few tenths of a degree of heading error at 45°
 * of tilt. So: Cov(p) = σ²·(JᵀJ)⁻¹ of the geometric fit (p: hard iron and the symmetric
 * soft iron, or hard iron and scale for the sphere), propagated to the heading over a
 * standard set of attitudes (every 30° of heading at level, at 60° pitch and at 60° roll:
 * the ±60° the reported figure speaks for),
 * gives the predicted 1-σ RMS heading error.
 */
#ifndef CALIB_CAL_PREDICT_H
#define CALIB_CAL_PREDICT_H

#include "calib/ellipsoid_fit.h"
#include "calib/vec3.h"

/* Predicted 1-σ RMS heading error (deg) of solution sol fitted to the n retained points
 * m_ut with residual RMS residual_rms_ut, in a field of dip dip_deg. sphere_model: the
 * 4-parameter model (W a multiple of I) instead of the 9-parameter one.
 * O(n·p² + 36·p·(p + heading)) flops, p ≤ 9; stack ~1 KB; no memory.
 * Returns NAN when n does not exceed the parameter count, or the normal matrix is not
 * positive definite (the points do not determine the parameters). */
float cal_predict_space_heading_error_deg(const struct ellipsoid_solution *sol, const vec3f_t *m_ut, int n,
                                    float residual_rms_ut, float dip_deg, int sphere_model);

/* The same prediction, resumable, for a caller that spreads it over main-loop passes:
 * begin (the normal matrix and its inverse: O(n·p² + p⁴)) → iterate (at most
 * max_attitudes of the 36 test attitudes per call; 1 while some are left) → finish. The
 * sequence gives exactly cal_predict_space_heading_error_deg() (which is that sequence);
 * begin returns -1 where that returns NAN. State: ~420 B. */
struct cal_predict_state {
    float p[9], cov[81];
    mat3f_t winv;
    vec3f_t hard_iron_ut;
    float f, cd, sd, sigma2, var_sum;
    int np, sphere, index, count;
};
int cal_predict_space_begin(struct cal_predict_state *st, const struct ellipsoid_solution *sol, const vec3f_t *m_ut,
                            int n, float residual_rms_ut, float dip_deg, int sphere_model);
/* The same begin from the fit's normal matrix (the points-free form). */
int cal_predict_space_begin_from_normal(struct cal_predict_state *st, const struct ellipsoid_solution *sol,
                                        const float *jtj, int n, float residual_rms_ut, float dip_deg,
                                        int sphere_model);
int cal_predict_space_iterate(struct cal_predict_state *st, int max_attitudes);
float cal_predict_space_finish(const struct cal_predict_state *st);
/* The same from the fit's normal matrix JᵀJ (np × np row-major, np = 4 sphere / 9 full,
 * the parameters of ellipsoid_moments.h) of n samples: the points-free form
 * (ellipsoid_moments_normal). */
float cal_predict_space_heading_error_from_normal_deg(const struct ellipsoid_solution *sol, const float *jtj, int n,
                                                      float residual_rms_ut, float dip_deg, int sphere_model);

/* The residual RMS to give the predictor (the *_begin functions' residual_rms_ut) for a fit
 * of n points and np parameters whose residual RMS is residual_rms_ut, when each point's
 * own noise is known (point_noise_ut, per axis, e.g. from the spread of a static capture;
 * <= 0: unknown, the residual is returned). The residual of n − np degrees of freedom (3
 * for 12 points and the 9-term ellipsoid) estimates σ poorly: its 1-99 % range is 0.2-2.0 σ.
 * The point noise has hundreds of degrees of freedom. So σ² = point² + misfit², where the
 * misfit is only what the residual shows beyond the 99 % point of noise alone:
 * misfit² = max(0, s² − χ²₉₉(n−np)/(n−np) · point²), s² = rms²·n/(n−np). Returned on the
 * residual's footing: sqrt(σ²·(n−np)/n). O(1). */
float cal_predict_noise_ut(float residual_rms_ut, int n, int np, float point_noise_ut);

#endif /* CALIB_CAL_PREDICT_H */
