/*
 * cal_solve_job.h — the on-site solve (CAL,END, or a PLANE_CIRCLE that completed its turn)
 * as a job of bounded steps, so the main loop keeps its output cadence while it solves.
 *
 *   cal_solve_job_start(s);                       // s: COLLECTING → SOLVING
 *   per main-loop pass with no sample due:
 *       if (cal_solve_job_step(s, model) == CAL_EVENT_SOLVED) reply RESULT
 *
 * Each step is one stage of the mode's solve (calib/cal_space.h stages, one LM iteration,
 * a few of the prediction's test attitudes, a handful of retained points of the
 * disturbance reference); the arithmetic is the all-at-once solve's, in the same order, so
 * the result is identical bit for bit (cal_session_end() is start + steps). Measured worst
 * step: docs/benchmarks.md. While SOLVING the session takes no samples and the model in
 * use must not change (the command reader holds further lines until the job is done).
 */
#ifndef FIRMWARE_CAL_SOLVE_JOB_H
#define FIRMWARE_CAL_SOLVE_JOB_H

#include "calib/compass_model.h"
#include "firmware/cal_session.h"

/* Prediction test attitudes per step, and disturbance-reference points per step. */
#define CAL_SOLVE_PREDICT_ATTITUDES_PER_STEP 6
#define CAL_SOLVE_REFERENCE_POINTS_PER_STEP 16
/* Rolling-deck prediction test attitudes per step (of CAL_DECK_PREDICT_ATTITUDES). */
#define CAL_SOLVE_DECK_ATTITUDES_PER_STEP 6
/* SPACE_POINTS: points folded into the solve's moments per step (a 10- and a 21-column
 * Givens row each: ≈ 6 k instructions). */
#define CAL_SOLVE_FOLD_POINTS_PER_STEP 8

void cal_solve_job_start(struct cal_session *s);
/* One step. Returns CAL_EVENT_SOLVED when the job finished with this step (s->state is
 * then CAL_SESSION_SOLVED, s->result and s->pending set as cal_session_end() sets them),
 * CAL_EVENT_NONE while more steps are needed or when no job runs. */
enum cal_event cal_solve_job_step(struct cal_session *s, const struct compass_model *model);

#endif
