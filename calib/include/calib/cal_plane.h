/*
 * cal_plane.h — PLANE_CIRCLE and PLANE_POINTS (without reference headings): a level
 * carrier turned about the vertical. The fit is 2-D, on the levelled (tilt-compensated)
 * horizontal components (Mx2, My2) of seed eq. 2, giving a 2-D hard iron h2 and a 2x2
 * soft-iron correction W2 (cal_ellipse.h).
 *
 * Frames: the points are given in the carrier frame (where "level" is defined: the
 * firmware's sessions rotate the factory-corrected sensor readings by the mounting first),
 * and the result is eq. 8 in that same frame; the caller maps it into the sensor frame
 * (A_sensor = Rᵀ·A·R, c_sensor = Rᵀ·c).
 *
 * Mapping into eq. 8 (struct onsite_params, applied before eq. 2):
 *     A = | W2  0 |      c = −A·(h2x, h2y, hz)
 *         | 0   1 |
 * This is exact only while the carrier frame coincides with the levelled frame, i.e. at
 * level: at a tilt τ, the vertical hard iron hz (unknown from a level turn unless the
 * expected vertical field is given) and the missing x/y–z soft-iron terms leak into the
 * heading as ~ τ·hz/H. The result is therefore flagged level_only (ICD §5: "PLANE_* modes
 * correct only near-level operation").
 *
 * Circle progress (struct cal_circle_tracker) needs no centre: it follows the direction of
 * the chord between successive anchor points of the horizontal-field trace. On any convex
 * closed curve (the distorted circle is an ellipse) that direction turns exactly 360° per
 * revolution, whatever the hard iron (the raw heading would not turn at all when the hard
 * iron exceeds the horizontal field). Anchors are at least CAL_PLANE_MIN_CHORD_UT apart
 * so the sensor noise cannot flip a chord; the unwrapped sum telescopes, so chord noise
 * does not accumulate. Samples too tilted are flagged, and so is a turn too fast for the
 * sample rate: the chord turn between anchors divided by the samples between them is the
 * mean heading step per sample.
 */
#ifndef CALIB_CAL_PLANE_H
#define CALIB_CAL_PLANE_H

#include "calib/cal_ellipse.h"
#include "calib/cal_plane_turn.h"
#include "calib/cal_quality.h"
#include "calib/cal_space.h"
#include "calib/vec3.h"

/* Default tilt limit of a plane calibration: at 5° the tilt-compensation error from an
 * unknown hz is already ~0.1·hz/H rad. */
#define CAL_PLANE_TILT_LIMIT_DEG 5.0f
/* Largest mean heading step per sample: above it a turn leaves fewer than 12 samples per
 * revolution (and the sensor filters lag). 30° at 10 Hz = 300°/s. The estimate carries
 * chord noise and the ellipse's uneven curvature (x2 at 1.4:1), hence the margin. */
#define CAL_PLANE_MAX_STEP_DEG 30.0f
#define CAL_PLANE_SECTORS 36   /* 10° sectors for coverage */
/* Anchor spacing: 40x a good sensor's noise (50 nT), and 23° of turn on the weakest
 * usable horizontal field (5 µT radius). */
#define CAL_PLANE_MIN_CHORD_UT 2.0f

struct cal_circle_tracker {
    float box_min_x, box_max_x, box_min_y, box_max_y;
    float anchor_x, anchor_y;   /* last anchor point of the trace */
    int since_anchor;           /* samples since the last anchor */
    float last_chord_deg;
    int have_chord;
    float unwrapped_deg;    /* signed turn since the start (clockwise positive) */
    float max_step_deg;     /* largest per-sample heading step seen */
    int samples;
    int tilted;             /* samples beyond the tilt limit */
    /* tilt of the accepted samples (deg): sums of pitch, roll and tilt², the largest tilt
     * (a rolling deck: cal_plane_deck.h) */
    float pitch_sum_deg, roll_sum_deg, tilt_sq_sum_deg2, tilt_max_deg;
    int too_fast;           /* steps beyond CAL_PLANE_MAX_STEP_DEG */
    struct cal_turn_bins bins;  /* chord directions passed (cal_plane_turn.h): the gap */
    float last_x_ut, last_y_ut; /* the last sample, and the step to it (hole test) */
    float last_step_ut;
    float typ_turn_deg;         /* turn of the last chord not across a hole */
    int hole_pending;           /* a jump since the last anchor: this chord crosses a hole */
    int after_hole;             /* the last chord crossed a hole */
};

enum cal_circle_flags {
    CIRCLE_TILTED = 1u << 0,    /* this sample beyond the tilt limit: do not use it */
    CIRCLE_TOO_FAST = 1u << 1,  /* heading step too large since the previous sample */
    CIRCLE_COMPLETE = 1u << 2,  /* the trace has turned through >= 360° */
};

/* Empty tracker. O(1). */
void cal_circle_tracker_init(struct cal_circle_tracker *t);

/* Track one sample: levelled field (Mx2, My2) and its pitch/roll (deg). Returns flags
 * (enum cal_circle_flags). Tilted samples do not move the tracker. O(1). */
unsigned cal_circle_tracker_add(struct cal_circle_tracker *t, float x_ut, float y_ut,
                                float pitch_deg, float roll_deg, float tilt_limit_deg);

struct cal_plane_options {
    float tilt_limit_deg;        /* default CAL_PLANE_TILT_LIMIT_DEG */
    float circle_max_gap_deg;    /* PLANE_CIRCLE: largest heading gap, default 30 */
    float max_gap_deg;           /* PLANE_POINTS: largest heading gap, default 120 */
    float max_residual_pct;      /* default 2 (of the horizontal field) */
    float expected_field_ut;     /* > 0 with expected_dip_deg: gives hz; else hz = 0 */
    float expected_dip_deg;
};

void cal_plane_options_default(struct cal_plane_options *opt);

/* Percentage of 10° sectors hit by the corrected horizontal directions W2(p − h2) of n
 * levelled points, and the largest gap between them (deg). O(n). */
float cal_plane_coverage_pct(const struct ellipse_solution *sol, const vec3f_t *level_ut, int n,
                             float *max_gap_deg);

/* PLANE_CIRCLE solve from O(1) state: acc holds every accepted sample; turn the tracker's
 * largest tilt, heading gap and coverage, and the mean vertical (cal_plane_turn.h). The
 * residual comes from the moments. Returns out->quality.reason: CAL_OK, TOO_FEW_POINTS
 * (< 5 samples), NOT_LEVEL (a sample beyond opt->tilt_limit_deg), POOR_COVERAGE (a heading
 * gap above opt->circle_max_gap_deg), NOT_ELLIPSOID, SOFT_IRON_IMPLAUSIBLE,
 * FIELD_IMPLAUSIBLE (horizontal field < 2 µT or > 80 µT), RESIDUAL_TOO_LARGE,
 * INVALID_INPUT, NUMERICAL. out->quality.level_only = 1. */
enum cal_reason cal_plane_circle_solve(const struct ellipse_acc *acc, const struct cal_plane_turn *turn,
                                       const struct cal_plane_options *opt, struct cal_result *out);

/* PLANE_POINTS without reference headings: n (4..64) static level points (carrier frame,
 * uncorrected). n >= 5: the
 * 2-D ellipse fit; n == 4: a circle fit (hard iron only, W2 = I: four points cannot
 * determine the 5 conic terms with any check left). Coverage is judged by the largest
 * heading gap (opt->max_gap_deg). Same reasons as cal_plane_circle_solve. */
enum cal_reason cal_plane_points_solve(const vec3f_t *mag_ut, const vec3f_t *acc_g, int n,
                                       const struct cal_plane_options *opt, struct cal_result *out);

#endif /* CALIB_CAL_PLANE_H */
