/*
 * trig.h — float sine and cosine for calib/ and firmware/, the same code on the host and
 * on the Cortex-M4 so that compass-sim and the QEMU/board images compute identical bits.
 *
 * Why not libm's sinf/cosf: newlib's carry a large-argument reduction (Payne-Hanek:
 * __kernel_rem_pio2f, __ieee754_rem_pio2f and the 198-word table two_over_pi, ~3.8 KiB of
 * flash) for arguments up to 2^127 that no caller here needs; the largest argument in the
 * firmware is a few turns (angles in radians, WMM longitudes, prediction attitudes).
 *
 * Method: Cody-Waite reduction by π/2 in three float parts (exact products for |k| ≤ 4096,
 * i.e. |x| ≤ TRIG_EXACT_MAX_RAD), then Taylor polynomials on |r| ≤ π/4 (degree 9 for sin,
 * 10 for cos; truncation below 3e-9). Accuracy over |x| ≤ TRIG_EXACT_MAX_RAD, against
 * double sin/cos (tests/calib_fit/test_trig.c): at most 1.49 ulp of the exact value where
 * |value| > 1e-3, 8.4e-8 absolute anywhere (the test holds it to 2 ulp + 2^-27). Beyond it the argument is first
 * reduced by whole turns in float (error ~ulp(x), what the float argument itself carries);
 * at |x| ≥ 2^24 (no fractional bits left) the result is that of 0. NaN and ±inf give NaN.
 */
#ifndef CALIB_TRIG_H
#define CALIB_TRIG_H

#define TRIG_EXACT_MAX_RAD 6433.0f

float trig_sinf(float x);
float trig_cosf(float x);

#endif /* CALIB_TRIG_H */
