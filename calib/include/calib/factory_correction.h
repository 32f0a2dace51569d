/*
 * factory_correction.h — the sensor's own errors, seed eqs. 4 and 5.
 *
 *   v1 = T(θa, θb, θc) · (k ⊙ v0 + o)
 *
 *         | cos θa cos θc    0      0 |
 *   T  =  | cos θa sin θc  cos θb   0 |        (θa, θb, θc) = (θ1, θ2, θ3) for the
 *         | sin θa         sin θb   1 |         magnetometer, (θ4, θ5, θ6) for the accel.
 *
 * v0: raw sensor-frame reading (µT or g), k: per-axis gain, o: per-axis offset (added after
 * the gain, in output units), θ: non-orthogonality angles in radians.
 * The magnetometer additionally carries a rotation `align` (magnetometer axes onto the
 * accelerometer axes, applied last); identity when unknown.
 */
#ifndef CALIB_FACTORY_CORRECTION_H
#define CALIB_FACTORY_CORRECTION_H

#include "calib/vec3.h"

struct factory_axis_params {
    vec3f_t gain;          /* k, dimensionless, nominal 1 */
    vec3f_t offset;        /* o, output units (µT or g), nominal 0 */
    vec3f_t nonorth_rad;   /* (θa, θb, θc), nominal 0 */
};

struct factory_params {
    struct factory_axis_params mag;
    struct factory_axis_params acc;
    mat3f_t mag_to_acc;    /* rotation applied to the corrected magnetometer, nominal I */
};

/* Nominal parameters: gains 1, offsets 0, angles 0, identity alignment. */
void factory_params_nominal(struct factory_params *p);

/* The lower-triangular T of eqs. 4/5 for the angles of one sensor. */
mat3f_t factory_nonorth_matrix(vec3f_t nonorth_rad);

/* Eq. 4/5 for one sensor: T·(k⊙v0 + o). O(1). */
vec3f_t factory_apply_axis(const struct factory_axis_params *p, vec3f_t raw);

/* Magnetometer: eq. 4 then the alignment rotation. Accelerometer: eq. 5. */
vec3f_t factory_apply_mag(const struct factory_params *p, vec3f_t raw_ut);
vec3f_t factory_apply_acc(const struct factory_params *p, vec3f_t raw_g);

/* Plausibility of stored parameters (flash is external input): finite, gains in
 * [0.5, 2], |offset| below 200 µT / 0.5 g, angles below 10°, alignment orthonormal. */
int factory_params_valid(const struct factory_params *p);

#endif /* CALIB_FACTORY_CORRECTION_H */
