/*
 * space_case.h — runs the float32 space calibration on synthetic data and measures the
 * heading error it leaves, shared by the calibration tests and the benchmark.
 */
#ifndef TESTS_CALIB_FIT_SPACE_CASE_H
#define TESTS_CALIB_FIT_SPACE_CASE_H

#include "calib/cal_coverage.h"
#include "calib/cal_space.h"
#include "synth.h"

#ifdef __cplusplus
extern "C" {
#endif

struct space_case {
    struct synth_distortion d;
    struct ellipsoid_acc acc;
    struct cal_point_buffer buf;
    /* The same points in double, as generated (before float conversion). */
    double m[CAL_POINT_BUFFER_MAX][3];
    double g[CAL_POINT_BUFFER_MAX][3];
    int n;
};

/* 12 icosahedral attitudes (twist from the rng), reading noise d->noise_ut, accel noise
 * acc_noise_g; folded into case->acc (scale = expected field when give_field) and buf. */
void space_case_icosa(struct space_case *sc, struct synth_rng *rng, double acc_noise_g,
                      int give_field);

struct heading_errors {
    double level_max_deg;    /* pitch = roll = 0, all headings */
    double tilt_max_deg;     /* pitch, roll in [-60, 60] */
    double level_rms_deg;
    double tilt_rms_deg;
};

/* Heading error of a correction m2 = A·m1 + c over a grid of attitudes, evaluated on the
 * noise-free distorted readings of d (headings every 15°, pitch/roll -60..60 step 30). */
void heading_error_grid(const struct synth_distortion *d, const double a[3][3],
                        const double c[3], struct heading_errors *out);
/* Same for struct onsite_params. */
void heading_error_grid_params(const struct synth_distortion *d, const struct onsite_params *p,
                               struct heading_errors *out);

#ifdef __cplusplus
}
#endif

#endif
