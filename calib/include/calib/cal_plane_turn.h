/*
 * cal_plane_turn.h — what a PLANE_CIRCLE turn keeps instead of retained points: O(1)
 * state, whatever the number of samples (issue 10 part 3).
 *
 * Heading coverage (struct cal_turn_bins): 72 bins of 5° of the circle tracker's unwrapped
 * chord direction (cal_plane.h). On the closed trace of the levelled field that direction
 * turns 360° per revolution whatever the hard iron, so it needs no centre and can be binned
 * at sample time. Each chord fills the span from the previous chord direction to its own,
 * widened by half its turn at both ends (a chord's direction is the trace's at the chord's
 * middle, so the anchors themselves lie half a turn out): a continuous turn covers every
 * direction it passed. Where samples are missing or refused the trace jumps: one sample
 * step far longer than the step before (CAL_TURN_HOLE_STEP_RATIO times, and at least
 * CAL_TURN_HOLE_MIN_STEP_UT, beyond the sensor noise of a fast-sampled turn). The chord
 * across the jump is a secant whose direction lies in the middle of the hole (it turns by
 * only half the hole), so it fills nothing, and the chord after it only its own typical
 * turn (the last continuous chord's) about its direction: a hole stays a hole. A chord
 * turning more than CAL_TURN_BINS_FILL_MAX_DEG fills nothing either. (A sparse turn that
 * speeds up by that ratio in one sample loses that chord's few degrees.)
 * A bin counts when its centre is covered. The largest heading gap is the longest circular run of empty
 * bins (multiple of 5°; 0 for a full turn, 360 for none).
 *
 * Means of the turn (struct cal_plane_level_acc): the vertical component of the levelled
 * uncorrected field and the unit gravity, summed over the accepted samples: the mean
 * vertical of W·(m − h) on a level turn (W leaves z alone) is then Σ gᵀm/n − ḡᵀ·h.
 *
 * Figures from the moments the fits already keep (no points):
 *   - the 2-D fit's residual: Σ (|W2(p − h2)|² − R²)² is ‖R_e·v‖² for the ellipse
 *     accumulator's triangle R_e and the conic v of the solution, and
 *     |b| − R ≈ (|b|² − R²)/(2R);
 *   - the mean of |A·m + c|² over the samples of an ellipsoid accumulator (quadratic in m:
 *     the triangle's products with its constant column);
 *   - the mean and variance of the vertical component gᵀ(A·m + c) over the samples of a
 *     rotation accumulator (linear in its terms g⊗u, g: its mean and its centred triangle).
 */
#ifndef CALIB_CAL_PLANE_TURN_H
#define CALIB_CAL_PLANE_TURN_H

#include <stdint.h>

#include "calib/cal_ellipse.h"
#include "calib/cal_rotation_acc.h"
#include "calib/ellipsoid_fit.h"
#include "calib/onsite_correction.h"
#include "calib/vec3.h"

#define CAL_TURN_BINS 72
#define CAL_TURN_BIN_DEG (360.0f / (float)CAL_TURN_BINS)
/* A chord turning more than this is a jump of the trace, not a turn through it: the level
 * turn's largest accepted heading gap (cal_plane_options.circle_max_gap_deg). */
#define CAL_TURN_BINS_FILL_MAX_DEG 30.0f
/* A sample step this many times the one before, and at least this long, is a jump over
 * a hole: 1 µT is 3° of a 20 µT horizontal field, 11° of 5 µT, and 5σ of the step noise
 * of a 100 nT sensor. */
#define CAL_TURN_HOLE_STEP_RATIO 2.0f
#define CAL_TURN_HOLE_MIN_STEP_UT 1.0f

struct cal_turn_bins {
    uint32_t bits[(CAL_TURN_BINS + 31) / 32];
};

void cal_turn_bins_init(struct cal_turn_bins *b);
/* Mark the bins whose centre lies in [lo_deg, hi_deg] (any real angles, lo <= hi; a span of
 * 360° or more marks all). O(bins covered). */
void cal_turn_bins_fill(struct cal_turn_bins *b, float lo_deg, float hi_deg);
/* Largest circular run of empty bins (deg): 0 when all are marked, 360 when none. */
float cal_turn_bins_gap_deg(const struct cal_turn_bins *b);
/* Share of marked bins (%). */
float cal_turn_bins_coverage_pct(const struct cal_turn_bins *b);

/* Sums over the accepted samples of a turn (carrier frame). */
struct cal_plane_level_acc {
    float vert_sum_ut;   /* Σ gᵀ·m (g unit gravity): the levelled field's vertical */
    vec3f_t down_carrier_sum; /* Σ g */
    int n;
};

void cal_plane_level_acc_init(struct cal_plane_level_acc *a);
/* One accepted sample: field m (µT) and accelerometer (g, any length > 0), carrier frame. */
void cal_plane_level_acc_add(struct cal_plane_level_acc *a, vec3f_t mag_carrier_ut, vec3f_t acc_carrier_g);

/* What a PLANE_CIRCLE solve needs of the turn besides the moments (no points). */
struct cal_plane_turn {
    int n;                 /* accepted samples */
    float tilt_max_deg;    /* largest tilt among them */
    float gap_deg;         /* largest heading gap (cal_turn_bins_gap_deg) */
    float coverage_pct;    /* heading coverage (cal_turn_bins_coverage_pct) */
    float mean_vert_ut;    /* mean gᵀ·m */
    vec3f_t mean_down_carrier; /* mean unit gravity */
    float hz_roll_ut;      /* vertical hard iron from the roll (cal_deck_hz_est_ut), 0 when not
                            * known: set by the caller, the deck fit's start */
};

/* The summary of a turn from its bins, sums and largest tilt. */
void cal_plane_turn_make(const struct cal_turn_bins *bins, const struct cal_plane_level_acc *level,
                         float tilt_max_deg, struct cal_plane_turn *out);

/* RMS (µT) of |W2(p − h2)| − R over the samples of acc for the ellipse sol (from the
 * moments, first order in the residual). NAN without samples. O(6²). */
float cal_ellipse_residual_rms_ut(const struct ellipse_acc *acc, const struct ellipse_solution *sol);

/* Mean of |A·m + c|² (µT²) over the samples of acc, p = (A, c). NAN without samples. O(10²). */
float cal_plane_mean_field_sq_ut2(const struct ellipsoid_acc *acc, const struct onsite_params *p);

/* Mean and variance (µT, µT²) of gᵀ·(A·m + c) over the (gated) samples of acc.
 * Returns -1 (outputs NAN) with fewer than 2 samples. O(12²). */
int cal_plane_vertical_stats(const struct cal_rotation_acc *acc, const struct onsite_params *p, float *mean_ut,
                             float *var_ut2);

#endif /* CALIB_CAL_PLANE_TURN_H */
