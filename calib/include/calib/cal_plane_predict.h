/*
 * cal_plane_predict.h — the largest heading error a plane calibration should be expected
 * to leave (the figure CAL,RESULT reports and the record stores), from three parts:
 *   - the fit's own 1-σ RMS heading error (noise and residual misfit through the fit:
 *     the covariance of the rolling-deck fit, or the 2-D fit's residual figure), times
 *     CAL_PREDICT_MAX_FACTOR, as the space modes do;
 *   - the rotation about the vertical that a level turn cannot see: both conditions it uses
 *     (constant horizontal magnitude; constant vertical component) hold for R_z(α)·W as
 *     well as for W, so an asymmetric soft iron leaves a constant heading offset α. The
 *     fit cannot measure α; the figure assumes the asymmetric part of an installation's
 *     soft iron is CAL_PLANE_ROT_PER_ANISOTROPY of its anisotropy (largest/smallest axis
 *     of the fitted horizontal correction, minus 1): α = that × (ratio − 1) rad. (A
 *     rolling deck can determine it: cal_plane_deck.h; then the covariance carries it.);
 *   - coverage: a turn with a heading gap g leaves the ellipse less pinned down in the
 *     gap; the 2-D figure grows by 1/(1 − g/360)² (a full turn: × 1).
 * The parts are combined in quadrature. O(1).
 */
#ifndef CALIB_CAL_PLANE_PREDICT_H
#define CALIB_CAL_PLANE_PREDICT_H

#include "calib/onsite_correction.h"
#include "calib/vec3.h"

/* Assumed asymmetric share of the horizontal soft iron (an in-plane rotation of
 * 0.13° for the seed-like iron's 9 % anisotropy). */
#define CAL_PLANE_ROT_PER_ANISOTROPY 0.025f

/* Largest over the deck fit's 36 level and tilted attitudes ≈ this many times its 1-σ RMS
 * (more than the space modes' CAL_PREDICT_MAX_FACTOR: measured on random rolling-deck
 * cases, tools/prediction_distribution.py --mode PLANE_DECK, docs/benchmarks.md). It was
 * 3.25 while the heading gap came from 64 retained points, whose decimation left 18-44°
 * on a full deck turn (coverage factor 1.19 on average); the turn's heading bins see
 * no gap there, so the factor carries that 1.19 (issue 10 part 3). */
#define CAL_PLANE_DECK_MAX_FACTOR 3.85f

/* Rotation term alone (deg) for the carrier-frame correction w (its horizontal block). */
float cal_plane_rotation_term_deg(const mat3f_t *w);

/* The assumed part of the figure (deg): the rotation term, 0 when the deck fitted it. */
float cal_plane_assumed_deg(const mat3f_t *w, int rotation_fitted);

/* The reported figure (deg) from the fit's 1-σ RMS heading error sigma_deg, the correction
 * w and the largest heading gap of the points (deg, 0..360). rotation_fitted: the rolling
 * deck determined the rotation (it is in sigma_deg then; no assumed term). deck: sigma_deg
 * is the rolling-deck fit's (over level and tilted attitudes): its max factor is
 * CAL_PLANE_DECK_MAX_FACTOR. NAN when sigma is not finite. */
float cal_plane_predict_max_deg(float sigma_deg, const mat3f_t *w, float max_gap_deg, int rotation_fitted,
                                int deck);

/* Largest gap (deg) between the headings of n points (carrier frame, mag_ut/acc_g)
 * through the carrier-frame correction p, levelled. O(n²) compares, n <= 64. */
float cal_plane_heading_gap_deg(const struct onsite_params *p, const vec3f_t *mag_ut, const vec3f_t *acc_g, int n);
/* The part of the largest heading gap of n points that is missing coverage: n points evenly
 * spread leave 360/n between them, which the fit's term (p/n) already counts, so only a
 * gap beyond that widens the figure. gap_deg itself for n < 2 (one point covers nothing). */
float cal_plane_points_missing_gap_deg(float gap_deg, int n);

/* The reported figure (deg) of PLANE_POINTS with reference headings: the deviation curve
 * (cal_deviation.h; 5 terms, 4 from 4 points) fitted to n points with residual RMS rms_deg
 * carries the rotation about the vertical (its constant A), so nothing is assumed. What is
 * left is the curve's own error and the reading's noise: CAL_PREDICT_MAX_FACTOR × σ ×
 * sqrt(p/n + 1), σ from the points' heading noise point_noise_deg (the capture's spread
 * over the horizontal field; <= 0: unknown) and the residual (cal_predict_noise_ut: the
 * residual of n − p degrees of freedom alone is a poor estimate of σ). NAN when n <= p.
 * O(1). */
float cal_plane_deviation_predict_max_deg(float rms_deg, int n, float point_noise_deg);

/* The fit's term of PLANE_POINTS without references, as a 1-σ figure for
 * cal_plane_predict_max_deg: the 2-D fit of 5 terms (hard iron, horizontal soft iron)
 * holds the same information as the deviation curve's B-E and leaves the same error, so
 * cal_plane_deviation_predict_max_deg() / CAL_PREDICT_MAX_FACTOR, with the field
 * residual and the captures' noise (µT, per axis) turned into heading through the
 * horizontal field horiz_ut. NAN when the point noise or the field is not known, or
 * n <= 5 (then the residual figure stays). O(1). */
float cal_plane_points_fit_sigma_deg(float residual_rms_ut, int n, float point_noise_ut, float horiz_ut);

/* The heading noise (deg, 1 σ) of one static reading on a level turn's calibration: the
 * samples' per-axis noise noise_ut (the fit's residual over the turn's samples: the noise
 * about a fitted ellipse) across the horizontal field horiz_ut, averaged over the
 * samples_per_reading of one reading (a POINT capture's worth at the turn's sample rate,
 * the reading PLANE_POINTS' figure counts with its captures' noise: "σ² again" in
 * cal_plane_deviation_predict_max_deg). What the user reads back includes it as much as
 * the fit's own error; the fit's 5 terms over N samples add σ²·5/N to it. NAN when the
 * field or the noise is not finite/positive or samples_per_reading < 1. O(1). */
float cal_plane_reading_sigma_deg(float noise_ut, float horiz_ut, float samples_per_reading);

#endif /* CALIB_CAL_PLANE_PREDICT_H */
