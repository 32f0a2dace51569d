/*
 * cal_deviation.h — the classical deviation curve of PLANE_POINTS with reference headings:
 *     dev(h) = A + B sin h + C cos h + D sin 2h + E cos 2h      (deg)
 * with dev = measured − reference, a function of the MEASURED heading h, so the
 * correction needs no iteration:  corrected = measured − dev(measured).
 * A: constant (mounting/lubber-line offset), B, C: semicircular (hard iron), D, E:
 * quadrantal (soft iron). Not expressible as struct onsite_params (it acts on the heading,
 * not on the field), hence its own parameter set.
 *
 * Points: >= 5 fit all five coefficients by least squares. Exactly 4 fit A, B, C, E with
 * D = 0: the usual 4-point swing at the cardinal headings has sin 2h = 0 at all four, so
 * D is unobservable there while cos 2h = ±1 still sees E.
 */
#ifndef CALIB_CAL_DEVIATION_H
#define CALIB_CAL_DEVIATION_H

#include "calib/cal_quality.h"

struct deviation_params {
    float a, b, c, d, e;   /* deg */
    int valid;             /* 0: do not apply */
};

/* Fit from n points (measured heading, reference heading), deg. O(n·25) flops, no memory.
 * Returns CAL_OK (out valid, *rms_deg the fit residual RMS when rms_deg != NULL),
 * TOO_FEW_POINTS (n < 4), POOR_COVERAGE (headings too bunched for the terms fitted: the
 * normal matrix's smallest eigenvalue per point below 0.05), INVALID_INPUT (non-finite),
 * NUMERICAL. On failure out->valid = 0. */
enum cal_reason cal_deviation_fit(const float *measured_deg, const float *reference_deg, int n,
                                  struct deviation_params *out, float *rms_deg);

/* dev(h) in deg (0 when !p->valid). O(1). */
float cal_deviation_at(const struct deviation_params *p, float heading_deg);

/* measured − dev(measured), wrapped to [0, 360). Identity when !p->valid. O(1). */
float cal_deviation_apply(const struct deviation_params *p, float measured_deg);

#endif /* CALIB_CAL_DEVIATION_H */
