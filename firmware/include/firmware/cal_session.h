/*
 * cal_session.h — an on-site calibration session (ICD §5 CAL,...): collects points or
 * samples in one of the four modes, solves with calib/, and holds the result until SAVE.
 * Until SAVE the active calibration is untouched (all-or-nothing).
 *
 * Memory: struct cal_session, static inside struct app (sizes in docs/calibration.md).
 */
#ifndef FIRMWARE_CAL_SESSION_H
#define FIRMWARE_CAL_SESSION_H

#include <stdint.h>

#include "calib/cal_acc_offset.h"
#include "calib/cal_coverage.h"
#include "calib/cal_direction_cells.h"
#include "calib/cal_rotation_acc.h"
#include "calib/cal_deviation.h"
#include "calib/cal_ellipse.h"
#include "calib/cal_plane.h"
#include "calib/cal_plane_deck.h"
#include "calib/cal_plane_turn.h"
#include "calib/cal_quality.h"
#include "calib/cal_space.h"
#include "calib/cal_space_moments.h"
#include "calib/compass_model.h"
#include "calib/ellipsoid_fit.h"
#include "calib/vec3.h"
#include "firmware/cal_space_points.h"
#include "firmware/onsite_record.h"

enum cal_session_state {
    CAL_SESSION_IDLE = 0,
    CAL_SESSION_COLLECTING,  /* START given: taking points / samples */
    CAL_SESSION_SOLVED,      /* END given: result held (OK or FAIL) until SAVE/ABORT/START */
    CAL_SESSION_SOLVING,     /* END given: the solve job runs (cal_solve_job.h); samples ignored */
};

/* POINT capture: the next CAL_POINT_CAPTURE_US of samples are averaged. */
#define CAL_POINT_CAPTURE_US 1000000u
/* Movement during a capture: the board moved when the mean direction of the second half
 * second differs from the first half's by more than CAL_MOVE_MAX_DEG, or by more than 4 σ of
 * what the capture's own noise lets the half-means wander (a drift, not noise), or when the
 * readings scatter beyond what any usable sensor's noise does (shaking). */
#define CAL_MOVE_MAX_DEG 0.5f
#define CAL_MOVE_ACC_STD_G 0.03f
#define CAL_MOVE_MAG_STD_FRAC 0.03f
/* Fewest samples a 1 s capture must hold (a 10 Hz sensor at minimum). */
#define CAL_POINT_MIN_SAMPLES 5
/* A drift between the half-means beyond this many σ of their noise is a movement. */
#define CAL_MOVE_DRIFT_SIGMAS 4.0f
/* SPACE_POINTS needs 12 points (ICD §5); a SPACE_ROTATION this many accepted samples. */
#define CAL_SPACE_POINTS_MIN 12
#define CAL_ROTATION_SAMPLES_MIN 30
/* PLANE_POINTS: the coverage figure reaches 100 % at this many points (one every 30°). */
#define CAL_PLANE_POINTS_FULL 12
/* Space rotation: accept a sample when the field direction moved this far since the last
 * accepted one (fraction of the field: 0.035 ≈ 2°) for the ellipsoid and retained points. */
#define CAL_ROTATION_MIN_STEP_FRAC 0.035f
/* SPACE_ROTATION coverage cells restart when the box centre of the field has moved this
 * far (fraction of the field) since they started: early samples binned about a poor
 * centre do not count (cal_direction_cells.h). */
#define CAL_CELLS_RECENTRE_FRAC 0.25f
/* PROGRESS report period in continuous modes. */
#define CAL_PROGRESS_PERIOD_US 1000000u
/* Plane circle: more than this share of samples too tilted fails the turn. */
#define CAL_PLANE_MAX_BAD_SHARE 0.2f
/* Plane circle on a rolling deck: the 2-D start's residual limit (% of the field) and
 * heading gap; the deck fit then applies the usual residual limit and the gap below, after
 * it has judged the attitude (linear acceleration blurs the start most). */
#define CAL_DECK_START_MAX_RESIDUAL_PCT 100.0f
#define CAL_DECK_START_MAX_GAP_DEG 360.0f
/* ... and the largest heading gap of the turn (the tracker's bins, cal_plane_turn.h) after
 * the deck fit: it judges the turn on a rolling deck (the tracker's count can lose a part
 * of it while the running hz settles). Wider than a level turn's 30°. */
#define CAL_DECK_MAX_GAP_DEG 60.0f
/* Plane circle: the least turn an explicit END accepts. */
#define CAL_PLANE_END_MIN_TURN_DEG 330.0f
/* PLANE_POINTS: the captured points (carrier frame) and their reference headings (NAN:
 * none). CAL,POINT beyond CAL_PLANE_POINTS_MAX is refused (POINT_BUFFER_FULL): points are
 * captured one by one, 8-12 make a swing. */
#define CAL_PLANE_POINTS_MAX 24
struct cal_plane_point_set {
    vec3f_t mag_carrier_ut[CAL_PLANE_POINTS_MAX];
    vec3f_t acc_carrier_g[CAL_PLANE_POINTS_MAX];
    float ref_heading_deg[CAL_PLANE_POINTS_MAX];
    int n;
};

/* One POINT capture, of factory-corrected sensor-frame samples. */
struct cal_capture {
    int active;
    uint64_t t_start_us;
    int n;
    vec3f_t mean_mag_sensor_ut, m2_mag_sensor; /* Welford mean and sum of squared deviations per axis */
    vec3f_t mean_acc_sensor_g, m2_acc_sensor;
    vec3f_t first_mag_sensor_ut, first_acc_sensor_g; /* sums over the first half of the capture */
    int first_n;
    int has_ref;
    float ref_heading_deg;
};

/* Events the session reports to the command layer after a sample. */
enum cal_event {
    CAL_EVENT_NONE = 0,
    CAL_EVENT_POINT_DONE,     /* a capture finished and was accepted */
    CAL_EVENT_POINT_MOVED,    /* a capture finished and was refused: the board moved */
    CAL_EVENT_POINT_INVALID,  /* a capture finished with too few/invalid samples */
    CAL_EVENT_PROGRESS,       /* continuous mode: time for a PROGRESS report */
    CAL_EVENT_AUTO_END,       /* plane circle: 360° covered, the solve job started */
    CAL_EVENT_SOLVED,         /* the solve job finished: result in s->result (cal_solve_job.h) */
};

/* The resumable solve (cal_solve_job.c): stage, the space solve's inputs and work, the
 * disturbance reference's running sums. */
struct cal_solve_job {
    int stage;
    int index;                   /* disturbance reference: next retained point */
    int ref_n;
    float field_sum, dip_sum;
    struct cal_space_options opt;
    /* One mode's work at a time: the space modes', or the plane modes' (reason so far, and
     * the plane circle's rolling-deck fit). */
    union {
        struct cal_space_moments_work space;
        struct {
            enum cal_reason plane_why;
            int plane_deck;              /* 1: the rolling-deck stages run */
            union {
                struct cal_plane_deck_work deck;     /* PLANE_CIRCLE on a rolling deck */
                struct cal_result plane_field_fit;   /* PLANE_POINTS with references: the 2-D
                                                        field fit (within the plane stage) */
            };
        };
    };
};

struct cal_session {
    enum cal_session_state state;   /* first: shares its word with factory_session.state */
    enum onsite_mode mode;
    float expected_field_ut;     /* 0: unknown */
    float expected_dip_deg;      /* valid when expected_field_ut > 0 */
    /* A POINT capture while collecting; the solve job while solving (never both). */
    union {
        struct cal_capture capture;
        struct cal_solve_job job;
    };
    float point_var_sum_ut2;     /* Σ over accepted captures of the per-axis variance of the mean */
    int ref_count;
    uint64_t next_progress_us;
    /* Moments of SPACE_ROTATION (sensor frame) and of the rolling-deck fit of a plane
     * circle (carrier frame): O(1) whatever the number of samples (issue 10). SPACE_POINTS
     * fills acc at END, from its points (cal_space_points.h). */
    struct ellipsoid_acc acc;          /* every accepted sample / point */
    struct cal_rotation_acc rot_acc;   /* g⊗m moments for the rotation step (12 columns) */
    /* What one mode collects besides (the others' state shares the memory). */
    union {
        /* Space modes. */
        struct {
            struct cal_direction_cells cells;  /* coverage */
            union {
                struct { /* SPACE_ROTATION */
                    vec3f_t last_accepted_mag_sensor_ut;
                    int have_last_accepted;
                };
                struct { /* SPACE_POINTS */
                    struct cal_space_points space_points;
                    float point_acc_var_sum_g2;        /* point_var_sum_ut2 for the accelerometer */
                    /* Written at END: the static rotation moments of the points, and the
                     * accelerometer offset step (kept with the result for CAL,ACC). */
                    struct cal_acc_offset_result acc_offset;
                    struct cal_rotation_acc_static rot_static;
                };
            };
        };
        /* Plane modes, in the carrier frame (where "level" is defined). PLANE_CIRCLE keeps
         * no points: every level sample in the ellipse moments, the turn tracker (with its
         * heading bins), the turn's sums and the running hz (cal_plane_turn.h).
         * PLANE_POINTS keeps its few captured points (solved as a set). */
        union {
            struct {
                struct ellipse_acc plane_acc;
                struct cal_circle_tracker tracker;
                struct cal_plane_level_acc level_acc;
                struct cal_deck_hz_est hz_est;     /* running hz of a rolling turn */
                /* The turn's first and latest sample times and sample count: its sample
                 * rate, for the reading term of the figure (cal_plane_predict.h). */
                uint64_t circle_first_us, circle_last_us;
                uint32_t circle_timed;
            };
            struct cal_plane_point_set plane_points;
        };
    };
    /* result */
    struct cal_result result;
    struct deviation_params deviation; /* PLANE_POINTS with references */
    struct cal_deck_info deck;         /* PLANE_CIRCLE: what the rolling-deck fit determined */
    struct onsite_record pending;      /* what SAVE would store (valid when result OK) */
};

/* Start a session in mode; expected_field_ut > 0 (and its dip) when the local field is
 * known (WMM). */
void cal_session_start(struct cal_session *s, enum onsite_mode mode, float expected_field_ut,
                       float expected_dip_deg, uint64_t now_us);
void cal_session_abort(struct cal_session *s);
/* The result was saved: back to idle. */
void cal_session_close(struct cal_session *s);
/* Begin a 1 s POINT capture (multi-point modes). Returns CAL_OK, CAL_FAIL_INVALID_INPUT
 * (wrong mode/state or a capture already running). */
int cal_session_point(struct cal_session *s, int has_ref, float ref_heading_deg, uint64_t now_us);
/* One sample through the active model (compass_correct): the session takes its
 * factory-corrected sensor-frame vectors; plane modes put them through the same model
 * without the on-site correction (compass_correct_uncalibrated) for the carrier frame.
 * Both vectors must be valid. */
enum cal_event cal_session_sample(struct cal_session *s, uint64_t t_us, const struct compass_reading *r,
                                  const struct compass_model *model);
/* Stop collecting and solve with the active model (its mounting); the result is in
 * s->result (and s->pending when OK, with its disturbance reference taken through the
 * model the pending record would make). All at once: cal_solve_job_start() and
 * cal_solve_job_step() until done (the firmware steps the job from its main loop). */
enum cal_reason cal_session_end(struct cal_session *s, const struct compass_model *model);
/* Pieces of the solve for cal_solve_job.c. The pending record without its disturbance
 * reference; then the reference over retained points [from, to) (sums in s->job), and
 * its value once every point is in. */
void cal_session_fill_pending_record(struct cal_session *s);
int cal_session_retained_count(const struct cal_session *s);
void cal_session_reference_points(struct cal_session *s, const struct compass_model *model, int from, int to);
void cal_session_reference_finish(struct cal_session *s);
/* Points so far and coverage (%). */
int cal_session_points(const struct cal_session *s);
float cal_session_coverage_pct(const struct cal_session *s);

#endif
