/* The factory solve as a state machine of bounded steps (factory_solve_job.h): each case
 * is one stage of calib/factory_solve.h. */
#include "firmware/factory_solve_job.h"

#include <string.h>

enum stage {
    STAGE_NONE = 0,
    STAGE_BEGIN,        /* input checks, temperatures, reference temperature */
    STAGE_ACC_START,    /* accelerometer: algebraic start */
    STAGE_ACC_LM,       /* one LM damping try per step */
    STAGE_ACC_FINISH,   /* its parameters, accelerometer → board alignment */
    STAGE_MAG_START,
    STAGE_MAG_LM,
    STAGE_MAG_FINISH,   /* its parameters, the dip invariant for mag → accel */
    STAGE_END,          /* reference headings, validity */
    STAGE_DONE,
};

void factory_solve_job_start(struct factory_session *s, const struct factory_params *current,
                             const struct factory_extension *current_ext)
{
    struct factory_solve_options *opt = &s->job_opt;
    memset(opt, 0, sizeof *opt);
    opt->solve_acc = (s->sensors & FACTORY_SENSORS_ACC) != 0;
    opt->solve_mag = (s->sensors & FACTORY_SENSORS_MAG) != 0;
    opt->field_ut = s->field_ut;
    opt->current = *current;
    opt->current_ext = *current_ext;
    s->capture.active = 0;
    s->state = FACTORY_SESSION_SOLVING;
    s->job_stage = STAGE_BEGIN;
}

static int next(enum factory_reason r, int stage) { return (r == FACTORY_OK) ? stage : STAGE_DONE; }

static int step(struct factory_session *s)
{
    struct factory_solve_job *j = &s->job;
    switch (s->job_stage) {
    case STAGE_BEGIN:
        return next(factory_solve_stage_begin(j, s->pos, s->n, &s->job_opt, &s->work, &s->result), STAGE_ACC_START);
    case STAGE_ACC_START:
        return next(factory_solve_stage_sensor_start(j, 0), STAGE_ACC_LM);
    case STAGE_ACC_LM:
        return factory_solve_stage_sensor_iterate(j) ? STAGE_ACC_LM : STAGE_ACC_FINISH;
    case STAGE_ACC_FINISH:
        return next(factory_solve_stage_acc_finish(j), STAGE_MAG_START);
    case STAGE_MAG_START:
        return next(factory_solve_stage_sensor_start(j, 1), STAGE_MAG_LM);
    case STAGE_MAG_LM:
        return factory_solve_stage_sensor_iterate(j) ? STAGE_MAG_LM : STAGE_MAG_FINISH;
    case STAGE_MAG_FINISH:
        return next(factory_solve_stage_mag_finish(j), STAGE_END);
    case STAGE_END:
        factory_solve_stage_end(j);
        return STAGE_DONE;
    default:
        return STAGE_DONE;
    }
}

enum factory_event factory_solve_job_step(struct factory_session *s)
{
    if (s->state != FACTORY_SESSION_SOLVING) {
        return FACTORY_EVENT_NONE;
    }
    s->job_stage = step(s);
    if (s->job_stage != STAGE_DONE) {
        return FACTORY_EVENT_NONE;
    }
    s->job_stage = STAGE_NONE;
    s->state = FACTORY_SESSION_SOLVED;
    return FACTORY_EVENT_SOLVED;
}
