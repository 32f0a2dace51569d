/*
 * onsite_correction.h — the carrier platform's hard and soft iron, seed eq. 8:
 *
 *   m2 = A · m1 + c          (A = A1..A9 row-major, c = A10..A12)
 *
 * m1 is the factory-corrected magnetometer in the sensor frame (µT), m2 the field with the
 * platform's interference removed. A calibration solved as m2 = W·(m1 − h) (hard iron h,
 * soft-iron inverse W) is stored as A = W, c = −W·h. Identity until calibrated.
 */
#ifndef CALIB_ONSITE_CORRECTION_H
#define CALIB_ONSITE_CORRECTION_H

#include "calib/vec3.h"

struct onsite_params {
    mat3f_t a;   /* A1..A9 */
    vec3f_t c;   /* A10..A12, µT */
};

void onsite_params_identity(struct onsite_params *p);
vec3f_t onsite_apply(const struct onsite_params *p, vec3f_t m1_ut);
/* Build from hard iron h and matrix W: A = W, c = −W h. */
void onsite_params_from_hard_soft(struct onsite_params *p, const mat3f_t *w, vec3f_t hard_iron_ut);
/* Stored parameters are plausible: finite, det(A) in [0.2, 5], |c| < 1000 µT. */
int onsite_params_valid(const struct onsite_params *p);

#endif /* CALIB_ONSITE_CORRECTION_H */
