/*
 * factory_solve_job.h — the factory solve (FACTORY,END) as a job of bounded steps, so the
 * main loop keeps its output cadence while it solves: the stages of calib/factory_solve.h,
 * one Levenberg-Marquardt damping try a step. The arithmetic is factory_solve()'s in the
 * same order (bit-identical result). While SOLVING the session takes no samples and the
 * command reader holds further lines.
 */
#ifndef FIRMWARE_FACTORY_SOLVE_JOB_H
#define FIRMWARE_FACTORY_SOLVE_JOB_H

#include "firmware/factory_session.h"

/* COLLECTING → SOLVING, against the parameters in use (copied: they must not change the
 * result if the record changes meanwhile). */
void factory_solve_job_start(struct factory_session *s, const struct factory_params *current,
                             const struct factory_extension *current_ext);
/* One step: FACTORY_EVENT_SOLVED when the job finished with it (state SOLVED, s->result
 * set), FACTORY_EVENT_NONE otherwise or when no job runs. */
enum factory_event factory_solve_job_step(struct factory_session *s);

#endif
