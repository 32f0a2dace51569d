/* factory_solve_internal.h — one sensor's fit, shared by factory_solve*.c only. */
#ifndef CALIB_FACTORY_SOLVE_INTERNAL_H
#define CALIB_FACTORY_SOLVE_INTERNAL_H

#include "calib/factory_solve.h"

/* Temperatures enter the fit as τ = dT / FACTORY_TEMP_SCALE_C so that every Jacobian column
 * is O(1) in float32. */
#define FACTORY_TEMP_SCALE_C 20.0f
#define FACTORY_LM_MAX_ITER 30

struct factory_sensor_fit {
    mat3f_t l;            /* T(θ)·diag(k) */
    vec3f_t h_out;        /* centre in reading units: o = −k ⊙ h */
    vec3f_t e_per_c;      /* centre drift per °C: δ = −k ⊙ e */
    vec3f_t gamma_per_c;  /* gain drift per °C */
    float m;              /* magnitude the correction is scaled to */
    float natural_m;      /* the ellipsoid's own geometric-mean radius */
    float rms;            /* residual RMS, reading units */
    int iterations;
};

/* v: n readings (µT or g), dt_c: n temperatures minus the reference (°C, 0 when unknown).
 * m_known > 0: scale to it; else the fitted radius. fit_offset_drift / fit_gain_drift: add
 * those 3 unknowns each. */
enum factory_reason factory_fit_sensor(const vec3f_t *v, const float *dt_c, int n, float m_known,
                                       float scale_guess, int fit_offset_drift, int fit_gain_drift,
                                       struct factory_solve_work *work, struct factory_sensor_fit *out);

/* The same fit, resumable: begin (the algebraic start), iterate (one LM damping try per call,
 * 1 while more are due), finish (determinacy check and results). factory_fit_sensor() is
 * that sequence. */
enum factory_reason factory_fit_sensor_begin(struct factory_fit_state *st, const vec3f_t *v, const float *dt_c, int n,
                                             float m_known, float scale_guess, int fit_offset_drift,
                                             int fit_gain_drift, struct factory_solve_work *work);
int factory_fit_sensor_iterate(struct factory_fit_state *st);
enum factory_reason factory_fit_sensor_finish(const struct factory_fit_state *st, struct factory_sensor_fit *out);

/* The corrected reading of a fit (reading units, sensor's triangular frame). */
vec3f_t factory_fit_apply(const struct factory_sensor_fit *f, vec3f_t v, float dt_c);

#endif
