/*
 * factory_solve.h — the factory calibration solved on the device (seed eqs. 4–5, ICD §8).
 *
 * Input: up to FACTORY_MAX_POSITIONS static positions, each the 1 s mean of the RAW
 * magnetometer (µT) and accelerometer (g) readings, its temperature, and optionally the
 * fixture's reference pitch, roll and heading (deg) of the board.
 *
 * Per sensor: |L·((1 + γ·τ) ⊙ v − h − e·τ)| = M for every position (accelerometer M = 1 g;
 * magnetometer M = the given field, else the fitted radius), L lower triangular with a
 * positive diagonal — exactly T(θ)·diag(k) of eqs. 4/5, so k, θ and o = −k⊙h follow in
 * closed form. Start: the on-site 10-term ellipsoid fit (ellipsoid_fit.h), its symmetric W
 * turned into the lower-triangular L with LᵀL = W² (not a symmetric root: the triangular
 * form pins the frame to the sensor's own X axis and XY plane, which is eq. 5's convention).
 * Then Levenberg–Marquardt on the geometric residuals over L, h and, with positions at two
 * or more temperatures, the offset drift e (and gain drift γ when the hot and cold halves
 * each cover all six faces). τ = T − T_ref.
 *
 * Alignment: magnetometer → accelerometer from the dip invariant (cal_rotation.h); with
 * reference pitch/roll, accelerometer → board by an absolute-orientation (Horn quaternion)
 * fit of the corrected gravity directions to the fixture's; with reference headings the
 * fixture's heading offset and the heading residual are reported.
 *
 * Unobservable without references: the accelerometer → board rotation (left as it was) and
 * the fixture's heading offset. Without a known field: the magnetometer's absolute scale
 * (gains are then relative, their geometric mean 1).
 *
 * Memory: the caller's position array (FACTORY_MAX_POSITIONS × 44 B) and scratch
 * (struct factory_solve_work, 1.8 KB); the solve's stack is measured in
 * docs/calibration-math.md §10. No heap, no I/O.
 */
#ifndef CALIB_FACTORY_SOLVE_H
#define CALIB_FACTORY_SOLVE_H

#include "calib/factory_correction.h"
#include "calib/vec3.h"

#define FACTORY_MAX_POSITIONS 32
/* 9 unknowns per sensor (plus 3 for drift): 12 positions leave a check. */
#define FACTORY_MIN_POSITIONS 12
/* A face counts as visited when that signed axis is within ~45° of down. */
#define FACTORY_FACE_MIN_COS 0.7f
/* Refusal limits. Accelerometer: gravity magnitude residual RMS (g). Magnetometer: field
 * magnitude residual RMS relative to M, and the dip scatter (deg): a clean, uniform field
 * gives a few nT and a few hundredths of a degree; iron near the fixture gives more. */
#define FACTORY_ACC_MAX_RMS_G 0.002f
#define FACTORY_MAG_MAX_RMS_FRAC 0.004f
#define FACTORY_MAX_DIP_RMS_DEG 0.25f
/* Fixture references must agree with the corrected gravity within this RMS (deg). */
#define FACTORY_MAX_REF_RMS_DEG 0.5f
/* Given field vs fitted radius. */
#define FACTORY_MAX_FIELD_DEV_FRAC 0.15f
/* Temperature drift is fitted when the positions span at least this (°C). */
#define FACTORY_MIN_TEMP_SPAN_C 5.0f

enum factory_reason {
    FACTORY_OK = 0,
    FACTORY_FAIL_TOO_FEW_POSITIONS,   /* < FACTORY_MIN_POSITIONS */
    FACTORY_FAIL_TOO_FEW_FACES,       /* not all six faces visited */
    FACTORY_FAIL_COPLANAR,            /* gravity or field directions (nearly) in one plane */
    FACTORY_FAIL_FIELD_NOT_UNIFORM,   /* field magnitude or dip not constant over positions */
    FACTORY_FAIL_GRAVITY_RESIDUAL,    /* |g| not constant: vibration, a position not static */
    FACTORY_FAIL_FIELD_IMPLAUSIBLE,   /* fitted field far from the given one, or absurd */
    FACTORY_FAIL_MIXED_REFERENCES,    /* some positions with fixture angles, some without */
    FACTORY_FAIL_REFERENCE_MISMATCH,  /* fixture angles disagree with the measured gravity */
    FACTORY_FAIL_POOR_COVERAGE,       /* the fit is not determined by these positions */
    FACTORY_FAIL_PARAMS_IMPLAUSIBLE,  /* result outside factory_params_valid ranges */
    FACTORY_FAIL_NUMERICAL,           /* non-convergence, non-finite */
    FACTORY_FAIL_INVALID_INPUT,       /* NaN, absurd readings, bad options */
    FACTORY_REASON_COUNT
};

const char *factory_reason_name(enum factory_reason r);

struct factory_position {
    vec3f_t mag_raw_ut;   /* 1 s mean, sensor frame, before any correction */
    vec3f_t acc_raw_g;
    float temp_c;         /* NAN when the temperature sensor gave nothing */
    int has_ref;
    float ref_pitch_deg, ref_roll_deg, ref_heading_deg; /* fixture, board frame, magnetic */
};

struct factory_solve_options {
    int solve_acc, solve_mag;  /* which sensors to solve; the other keeps `current` */
    float field_ut;            /* > 0: the known field magnitude; else unknown */
    struct factory_params current;      /* parameters in use (the unsolved sensor's) */
    struct factory_extension current_ext;
};

struct factory_sensor_quality {
    float rms;              /* magnitude residual RMS: g (accel) or µT (mag) */
    int iterations;
    int drift_offset, drift_gain; /* drift terms fitted */
};

struct factory_solve_result {
    enum factory_reason reason;
    int positions, faces;
    struct factory_params params;       /* valid when reason == FACTORY_OK */
    struct factory_extension ext;
    struct factory_sensor_quality acc, mag;
    float field_ut;          /* M the magnetometer is scaled to */
    int field_known;         /* M given (absolute gains) or the fitted radius (relative) */
    float dip_deg, dip_rms_deg;
    int mag_align_axes;      /* rotation axes observed by the dip invariant (0..3) */
    int acc_align_observed;  /* fixture pitch/roll given: accelerometer → board solved */
    float ref_tilt_rms_deg;  /* corrected gravity vs fixture, RMS (deg); NAN without refs */
    int heading_ref_count;   /* positions with a usable reference heading (|pitch| ≤ 60°) */
    float heading_offset_deg, heading_ref_rms_deg; /* mean and RMS of heading − reference */
    float temp_min_c, temp_max_c;
};

/* Per-position scratch of the solve, owned by the caller (static in the firmware) so that
 * the solve's stack does not grow with FACTORY_MAX_POSITIONS. */
struct factory_solve_work {
    float dt_c[FACTORY_MAX_POSITIONS], tau[FACTORY_MAX_POSITIONS];
    vec3f_t acc_s[FACTORY_MAX_POSITIONS], mag_s[FACTORY_MAX_POSITIONS];
    vec3f_t a[FACTORY_MAX_POSITIONS], b[FACTORY_MAX_POSITIONS], u[FACTORY_MAX_POSITIONS];
};

/* One sensor's Levenberg-Marquardt fit in progress (factory_solve_sensor.c). */
struct factory_fit_problem {
    const vec3f_t *u;     /* readings / M */
    const float *tau;     /* dT / FACTORY_TEMP_SCALE_C */
    int n, np, drift_offset, drift_gain;
};
struct factory_fit_state {
    struct factory_fit_problem p;
    float x[15];          /* L (6), h (3), offset drift (3), gain drift (3) */
    float cost, lambda, m, natural_m, step_norm;
    int it, tries, accepted, stopped;
};

/* The solve in stages, for a caller that spreads it over main-loop passes (the firmware's
 * factory session job); factory_solve() is exactly this sequence, so both give the same
 * result bit for bit:
 *     if (factory_solve_stage_begin(&j, pos, n, opt, work, out) == FACTORY_OK
 *         && factory_solve_stage_sensor_start(&j, 0) == FACTORY_OK) {   (accelerometer)
 *         while (factory_solve_stage_sensor_iterate(&j)) {}             (one LM damping try)
 *         if (factory_solve_stage_acc_finish(&j) == FACTORY_OK
 *             && factory_solve_stage_sensor_start(&j, 1) == FACTORY_OK) {   (magnetometer)
 *             while (factory_solve_stage_sensor_iterate(&j)) {}
 *             if (factory_solve_stage_mag_finish(&j) == FACTORY_OK) factory_solve_stage_end(&j);
 *         }
 *     }
 * Each stage returns out->reason; anything but FACTORY_OK ends the solve. pos, opt, work
 * and out must stay in place until the end. */
struct factory_solve_job {
    const struct factory_position *pos;
    int n;
    const struct factory_solve_options *opt;
    struct factory_solve_work *work;
    struct factory_solve_result *out;
    int all_temp, drift_offset, drift_gain, fitting;
    float t_ref;
    mat3f_t rab, rma;
    struct factory_fit_state fit;
};
enum factory_reason factory_solve_stage_begin(struct factory_solve_job *j, const struct factory_position *pos, int n,
                                              const struct factory_solve_options *opt,
                                              struct factory_solve_work *work, struct factory_solve_result *out);
enum factory_reason factory_solve_stage_sensor_start(struct factory_solve_job *j, int mag);
int factory_solve_stage_sensor_iterate(struct factory_solve_job *j);
enum factory_reason factory_solve_stage_acc_finish(struct factory_solve_job *j);
enum factory_reason factory_solve_stage_mag_finish(struct factory_solve_job *j);
void factory_solve_stage_end(struct factory_solve_job *j);

/* Solve. n positions (≤ FACTORY_MAX_POSITIONS). O(n · 10^4) flops, stack ~2 KB.
 * Always fills out->reason (and the quality fields reached). */
void factory_solve(const struct factory_position *pos, int n, const struct factory_solve_options *opt,
                   struct factory_solve_work *work, struct factory_solve_result *out);

/* Number of the six signed axes (±X ±Y ±Z) that point down (cos ≥ FACTORY_FACE_MIN_COS of
 * the normalised accelerometer) in at least one of the positions; bit i of *mask set for
 * +X, −X, +Y, −Y, +Z, −Z. */
int factory_faces_visited(const struct factory_position *pos, int n, unsigned *mask);

/* ---- building blocks (factory_solve_sensor.c, factory_solve_align.c) ---- */

/* Lower-triangular L (positive diagonal) with LᵀL = S, S symmetric positive definite.
 * Returns 0 or -1. */
int factory_lower_from_gram(const mat3f_t *s, mat3f_t *l);

/* L = T(θ)·diag(k) → k and θ. Returns 0 or -1 (not such a matrix). */
int factory_decompose_lower(const mat3f_t *l, vec3f_t *gain, vec3f_t *nonorth_rad);

/* Rotation R minimising Σ|R a_i − b_i|² (unit vectors), Horn's quaternion method.
 * Returns 0, or -1 (fewer than 2 independent directions, non-finite). */
int factory_absolute_orientation(const vec3f_t *a, const vec3f_t *b, int n, mat3f_t *r);

/* Unit gravity in the board frame (gravity-positive, ICD §1) for a pitch and roll (deg). */
vec3f_t factory_gravity_from_angles(float pitch_deg, float roll_deg);

#endif /* CALIB_FACTORY_SOLVE_H */
