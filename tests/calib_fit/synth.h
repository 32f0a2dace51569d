/*
 * synth.h — synthetic magnetometer/accelerometer data with a known distortion, in double
 * precision, for the calibration tests.
 *
 * True field in NED from (F, dip): B = F·(cos dip, 0, sin dip). An attitude is the
 * body-to-NED rotation C (ZYX Euler: C = Rz(ψ)·Ry(θ)·Rx(φ), the frames of attitude.h);
 * the body sees b = Cᵀ·B and the gravity-positive accelerometer g = Cᵀ·(0, 0, 1).
 * The distortion is the inverse of a correction A = R·W (W symmetric, R a small
 * rotation): m1 = A⁻¹·b + h + noise.
 */
#ifndef TESTS_CALIB_FIT_SYNTH_H
#define TESTS_CALIB_FIT_SYNTH_H

#ifdef __cplusplus
extern "C" {
#endif

struct synth_rng {
    unsigned long long state;
};

struct synth_ranges {
    double hard_max_frac;   /* |h| up to this times the field */
    double gain_min, gain_max;
    double offdiag_max;
    double rot_max_deg;
    double noise_max_ut;    /* per-axis Gaussian sigma drawn uniformly up to this */
    double field_min_ut, field_max_ut;
    double dip_max_deg;     /* dip uniform in [-max, max] */
};

struct synth_distortion {
    double w[3][3];   /* true symmetric soft-iron correction */
    double r[3][3];   /* true rotation */
    double a[3][3];   /* A = R·W */
    double s[3][3];   /* A⁻¹ */
    double h[3];      /* hard iron, µT */
    double field_ut, dip_deg;
    double noise_ut;
};

void synth_seed(struct synth_rng *rng, unsigned long long seed);
double synth_uniform(struct synth_rng *rng, double lo, double hi);
double synth_gauss(struct synth_rng *rng);

/* The ranges: hard iron to 1.2 F, gains 0.7-1.3, off-diagonals 0.15, rotation 3°,
 * noise 200 nT, field 22-65 µT, dip ±80°. */
void synth_default_ranges(struct synth_ranges *r);
void synth_random_distortion(struct synth_rng *rng, const struct synth_ranges *ranges,
                             struct synth_distortion *d);
/* Identity distortion with a given field. */
void synth_identity_distortion(struct synth_distortion *d, double field_ut, double dip_deg);

/* C from ZYX Euler angles (deg). */
void synth_euler_to_c(double heading_deg, double pitch_deg, double roll_deg, double c[3][3]);
/* The i-th of 12 attitudes (0 <= i < 12) that put the body-frame field on the vertices of
 * an icosahedron, each twisted about the field by a different angle so the gravity
 * directions spread as well. twist0_deg varies the whole set. */
void synth_icosa_attitude(const struct synth_distortion *d, int i, double twist0_deg,
                          double c[3][3]);
/* True body field b and gravity g for attitude C. */
void synth_body(const struct synth_distortion *d, const double c[3][3], double b[3], double g[3]);
/* Distorted reading of b plus Gaussian noise of sigma noise_ut per axis (rng may be NULL
 * when noise_ut == 0). */
void synth_measure(const struct synth_distortion *d, const double b[3], double noise_ut,
                   struct synth_rng *rng, double m1[3]);
/* Seed eqs. 1-3 in double: tilt-compensated heading (deg, [0, 360)). */
double synth_heading_deg(const double g[3], const double m[3]);
/* Signed difference a − b wrapped to (-180, 180]. */
double synth_angle_diff_deg(double a, double b);

#ifdef __cplusplus
}
#endif

#endif /* TESTS_CALIB_FIT_SYNTH_H */
