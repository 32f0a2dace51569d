/*
 * factory_session.h — the factory calibration session (ICD §8 FACTORY,START/POINT/END):
 * 1 s averaged static positions of the RAW sensors (and temperature), the solve of
 * calib/factory_solve.h, and the result held until FACTORY,SAVE (the parameters in use do
 * not change before SAVE).
 *
 * Memory (static, inside struct app): FACTORY_MAX_POSITIONS (32) positions of 44 bytes,
 * the solve's scratch and result: sizeof(struct factory_session), ~3.5 KB (docs/benchmarks.md).
 */
#ifndef FIRMWARE_FACTORY_SESSION_H
#define FIRMWARE_FACTORY_SESSION_H

#include <stdint.h>

#include "calib/factory_solve.h"

/* Values apart from enum cal_session_state's (IDLE is 0 in both): the two sessions share
 * one RAM area in struct app, and the state word at its start tells whose it is. */
enum factory_session_state {
    FACTORY_SESSION_IDLE = 0,
    FACTORY_SESSION_COLLECTING = 0x10,  /* START given: taking positions */
    FACTORY_SESSION_SOLVED = 0x11,      /* END given: result held (OK or FAIL) until SAVE/ABORT/START */
    FACTORY_SESSION_SOLVING = 0x12,     /* END given: the solve job runs (factory_solve_job.h) */
};

enum factory_sensors { FACTORY_SENSORS_ACC = 1, FACTORY_SENSORS_MAG = 2, FACTORY_SENSORS_BOTH = 3 };

#define FACTORY_POINT_CAPTURE_US 1000000u
#define FACTORY_POINT_MIN_SAMPLES 5
/* Moved during a capture: the half-second means differ in direction by more than this
 * (or 4 σ of the capture's own noise, whichever is larger), or the readings scatter beyond
 * any still sensor's noise. A fixture is rigid: tighter than the on-site 0.5°. */
#define FACTORY_MOVE_MAX_DEG 0.1f
#define FACTORY_MOVE_ACC_STD_G 0.01f
#define FACTORY_MOVE_MAG_STD_FRAC 0.01f

struct factory_capture {
    int active;
    uint64_t t_start_us;
    int n, first_n, temp_n;
    vec3f_t mean_mag, m2_mag, mean_acc, m2_acc;  /* Welford */
    vec3f_t first_mag, first_acc;                /* sums over the first half */
    float temp_sum;
    struct factory_position ref;                 /* the reference angles given with POINT */
};

enum factory_event {
    FACTORY_EVENT_NONE = 0,
    FACTORY_EVENT_POINT_DONE,
    FACTORY_EVENT_POINT_MOVED,
    FACTORY_EVENT_POINT_INVALID,
    FACTORY_EVENT_SOLVED,           /* the solve job finished: result in s->result */
};

struct factory_session {
    enum factory_session_state state;   /* first: shares its word with cal_session.state */
    enum factory_sensors sensors;
    float field_ut;                 /* 0: unknown */
    int n;
    struct factory_position pos[FACTORY_MAX_POSITIONS];
    struct factory_capture capture;
    enum factory_event event;       /* of the latest sample, until taken */
    struct factory_solve_result result;
    struct factory_solve_work work;
    /* while FACTORY_SESSION_SOLVING (factory_solve_job.c) */
    int job_stage;
    struct factory_solve_options job_opt;
    struct factory_solve_job job;
};

void factory_session_start(struct factory_session *s, enum factory_sensors sensors, float field_ut);
void factory_session_abort(struct factory_session *s);
/* Begin a 1 s capture. Returns 0, or -1 (not collecting, capture running, positions full). */
int factory_session_point(struct factory_session *s, int has_ref, float pitch_deg, float roll_deg,
                          float heading_deg, uint64_t now_us);
/* One raw sample (sensor frame, before any correction) and the temperature (NAN: none). */
enum factory_event factory_session_sample(struct factory_session *s, uint64_t t_us, vec3f_t mag_raw_ut,
                                          vec3f_t acc_raw_g, float temp_c);
/* The latest sample's event, once (then FACTORY_EVENT_NONE). */
enum factory_event factory_session_take_event(struct factory_session *s);
/* Stop collecting and solve against the parameters in use; the result is in s->result.
 * All at once: factory_solve_job_start() and its steps until done (the firmware steps the
 * job from its main loop instead). */
enum factory_reason factory_session_end(struct factory_session *s, const struct factory_params *current,
                                        const struct factory_extension *current_ext);

#endif
