/*
 * cal_quality.h — why an on-site calibration failed, and how good it is when it did not.
 *
 * Every solver in calib/ that can refuse returns one enum cal_reason; CAL_OK is 0 so the
 * value doubles as a success test. Thresholds behind the reasons are relative to the
 * fitted or expected field (22-65 µT worldwide), never absolute µT.
 */
#ifndef CALIB_CAL_QUALITY_H
#define CALIB_CAL_QUALITY_H

enum cal_reason {
    CAL_OK = 0,
    CAL_FAIL_TOO_FEW_POINTS,       /* fewer samples/points than the model's unknowns need */
    CAL_FAIL_COPLANAR,             /* samples (nearly) on a plane or a line: turn/tilt more */
    CAL_FAIL_NOT_ELLIPSOID,        /* the quadric fitted is not an ellipsoid/ellipse */
    CAL_FAIL_FIELD_IMPLAUSIBLE,    /* fitted field outside expected ±tol, or 15..80 µT */
    CAL_FAIL_RESIDUAL_TOO_LARGE,   /* samples scatter too much about the fit (moving iron?) */
    CAL_FAIL_SOFT_IRON_IMPLAUSIBLE,/* correction's axis ratio extreme: iron too close */
    CAL_FAIL_NUMERICAL,            /* solver did not converge / non-finite intermediate */
    CAL_FAIL_POOR_COVERAGE,        /* too little of the circle/sphere was visited */
    CAL_FAIL_NOT_LEVEL,            /* plane mode with too much tilt */
    CAL_FAIL_INVALID_INPUT,        /* NaN/inf or absurd sample, bad arguments */
    CAL_FAIL_INCOMPLETE_TURN,      /* plane circle ended before a full 360° turn */
    CAL_FAIL_TOO_FAST,             /* turned too fast for the sample rate */
    CAL_FAIL_ACCELERATION,         /* plane circle on a deck: linear acceleration spoils the tilt */
    CAL_REASON_COUNT
};

/* Upper-case name of a reason ("OK", "TOO_FEW_POINTS", ...); "UNKNOWN" out of range.
 * O(1), returns a static string. */
const char *cal_reason_name(enum cal_reason reason);

/* One-line advice for the operator, e.g. "tilt the carrier more"; O(1), static string. */
const char *cal_reason_advice(enum cal_reason reason);

struct cal_quality {
    enum cal_reason reason;      /* CAL_OK or why the solve was refused */
    int points_used;             /* samples in the fit (accumulated) */
    int points_refined;          /* retained points used by the geometric refinement */
    float field_ut;              /* fitted field magnitude M */
    float residual_rms_ut;       /* RMS of |corrected| - M over the retained points */
    float residual_pct;          /* the same in % of M */
    float coverage_pct;          /* sphere cells (space) or 10° sectors (plane) visited */
    float spread_ratio;          /* smallest/largest eigenvalue of the sample scatter */
    float dip_deg;               /* dip fitted by the rotation recovery (NAN if none) */
    int rotation_observed;       /* 1: all three rotation axes observed and corrected */
    float heading_error_deg;     /* predicted 1-sigma heading error after calibration */
    /* The figure reported (CAL,RESULT) and stored: the largest heading error expected over
     * attitudes to ±60° (space modes: CAL_PREDICT_MAX_FACTOR × the 1-σ RMS of the
     * magnetic fit combined with the rotation step's own error); NAN where not computed
     * (then heading_error_deg is reported). */
    float heading_error_max_deg;
    /* The part of heading_error_max_deg that is an assumption, not a measurement (deg):
     * plane modes without reference headings, the allowance for the rotation about the
     * vertical that level data cannot see (cal_plane_predict.h); 0 where everything was
     * measured; NAN where not computed. Sent after the model in a LEVEL_ONLY RESULT. */
    float assumed_error_deg;
    int level_only;              /* 1: plane mode, correct only near level */
    int hard_iron_only;          /* 1: the reduced (sphere) model was chosen: no soft iron */
};

/* Largest over a sweep of attitudes ≈ this many times the 1-σ RMS (measured on random
 * cases: tools/prediction_distribution.py, docs/benchmarks.md). */
#define CAL_PREDICT_MAX_FACTOR 2.5f

/* The figure to report: heading_error_max_deg when computed, else heading_error_deg. */
float cal_quality_reported_error_deg(const struct cal_quality *q);

/* Reset to "nothing known": reason NUMERICAL, counts 0, floats NAN. O(1). */
void cal_quality_reset(struct cal_quality *q);

/* The heading error (deg, 1 σ) that noise alone leaves after a fit, from its residual: the
 * residual RMS of points_used points, of which fit_dof degrees of freedom were absorbed by
 * the fit, unbiased to the noise σ = rms · sqrt(N / (N − fit_dof)); then
 * deg(σ / H · sqrt(n_params / N)) in a horizontal field H = horiz_field_ut. (The parameter
 * covariance σ²·(JᵀJ)⁻¹ of well-spread points spreads σ²·p/N over the parameters; its
 * effect on heading is that divided by H.) The covariance-based predictor of space fits
 * is cal_predict_space_heading_error_deg() (cal_predict.h); this is its fallback and the
 * plane fits' estimate. Returns NAN on non-positive arguments. O(1). */
float cal_heading_error_from_residual_deg(float residual_rms_ut, int points_used, int fit_dof, int n_params,
                                          float horiz_field_ut);

#endif /* CALIB_CAL_QUALITY_H */
