/* The on-site solve as a state machine of bounded steps (cal_solve_job.h). Each case is
 * one call (or one iteration) of the solve cal_session_end() used to run in one go. */
#include "firmware/cal_solve_job.h"

#include <math.h>

#include "calib/cal_space_moments.h"
#include "firmware/cal_session_plane.h"

enum stage {
    STAGE_NONE = 0,
    STAGE_SPACE_POINTS_FOLD,  /* SPACE_POINTS: its points into the moments, a few per step */
    STAGE_SPACE_BEGIN,      /* options, the accelerometer's offset, input checks */
    STAGE_FULL,             /* 10-term algebraic fit */
    STAGE_FULL_REFINE,      /* its refinement on the moments */
    STAGE_SPHERE,           /* sphere fit */
    STAGE_SPHERE_REFINE,    /* its refinement */
    STAGE_SELECT,           /* model choice, residual */
    STAGE_ROTATION,         /* rotation step, dip */
    STAGE_PREDICT_BEGIN,    /* parameter covariance */
    STAGE_PREDICT,          /* CAL_SOLVE_PREDICT_ATTITUDES_PER_STEP test attitudes per step */
    STAGE_SPACE_FINISH,     /* prediction checks, eq. 8 parameters */
    STAGE_PLANE,            /* the plane modes' fits (PLANE_CIRCLE: the 2-D start) */
    STAGE_PLANE_DECK,       /* rolling deck: the start, then half a Gauss–Newton iteration (or of
                               the hold decision) per step */
    STAGE_PLANE_DECK_FINISH,          /* rolling deck: dip check, retained points, params */
    STAGE_PLANE_DECK_PREDICT_BEGIN,   /* rolling deck: covariance of the heading figure (2 steps) */
    STAGE_PLANE_DECK_PREDICT,         /* CAL_SOLVE_DECK_ATTITUDES_PER_STEP test attitudes */
    STAGE_PLANE_FINISH,     /* the plane prediction, the sensor frame */
    STAGE_PENDING,          /* the record SAVE would store */
    STAGE_REFERENCE,        /* its disturbance reference, a few retained points per step */
    STAGE_DONE,
};

void cal_solve_job_start(struct cal_session *s)
{
    s->capture.active = 0;
    s->state = CAL_SESSION_SOLVING;
    s->job.index = 0;
    if (s->mode == ONSITE_SPACE_POINTS) {
        s->job.stage = STAGE_SPACE_POINTS_FOLD;
    } else {
        s->job.stage = (s->mode == ONSITE_SPACE_ROTATION) ? STAGE_SPACE_BEGIN : STAGE_PLANE;
    }
}

/* SPACE_POINTS keeps its points while collecting; the solve's moments are made here, in
 * the order the points were taken (the same moments as when they were folded per POINT). */
static int fold_points(struct cal_session *s)
{
    struct cal_solve_job *j = &s->job;
    if (j->index == 0) {
        ellipsoid_acc_init(&s->acc, s->expected_field_ut);
        cal_rotation_acc_static_init(&s->rot_static, s->expected_field_ut);
    }
    int to = j->index + CAL_SOLVE_FOLD_POINTS_PER_STEP;
    cal_space_points_fold(&s->space_points, j->index, to, &s->acc, &s->rot_static);
    j->index = to;
    return to < s->space_points.n;
}

/* The space solve's options; SPACE_POINTS first takes the accelerometer's share: its offset
 * from the points' gravity (|g| = 1 g), used by the rotation step and stored with the
 * result. */
static void space_options(struct cal_session *s)
{
    struct cal_space_options *opt = &s->job.opt;
    cal_space_options_default(opt);
    opt->expected_field_ut = s->expected_field_ut;
    opt->min_points = (s->mode == ONSITE_SPACE_POINTS) ? CAL_SPACE_POINTS_MIN : CAL_ROTATION_SAMPLES_MIN;
    const int n = s->acc.count;
    if (s->mode == ONSITE_SPACE_POINTS && n > 0) {
        opt->point_noise_ut = sqrtf(s->point_var_sum_ut2 / (float)n);
        struct cal_acc_offset_acc gravity;
        cal_space_points_acc_offset_moments(&s->space_points, &gravity);
        cal_acc_offset_solve(&gravity, sqrtf(s->point_acc_var_sum_g2 / (float)n), &s->acc_offset);
        if (s->acc_offset.status == CAL_ACC_OFFSET_ESTIMATED) {
            opt->acc_offset_g = s->acc_offset.offset_sensor_g;
            opt->acc_offset_std_err_g = s->acc_offset.std_err_g;
        }
    }
}

/* The solve's reason is known: keep it, and go on to the record when it is OK. */
static int solved(struct cal_session *s, enum cal_reason why)
{
    s->result.quality.reason = why;
    return (why == CAL_OK) ? STAGE_PENDING : STAGE_DONE;
}

static int step(struct cal_session *s, const struct compass_model *model)
{
    struct cal_solve_job *j = &s->job;
    struct cal_space_moments_work *w = &j->space;
    enum cal_reason r;
    switch (j->stage) {
    case STAGE_SPACE_POINTS_FOLD:
        return fold_points(s) ? STAGE_SPACE_POINTS_FOLD : STAGE_SPACE_BEGIN;
    case STAGE_SPACE_BEGIN:
        space_options(s);
        r = cal_space_moments_stage_begin(w, &s->acc,
                                          (s->mode == ONSITE_SPACE_POINTS) ? &s->rot_static.h : &s->rot_acc.h,
                                          &j->opt, cal_direction_cells_pct(&s->cells), &s->result);
        return (r == CAL_OK) ? STAGE_FULL : solved(s, r);
    case STAGE_FULL:
        cal_space_moments_stage_full(w);
        return STAGE_FULL_REFINE;
    case STAGE_FULL_REFINE:
        cal_space_moments_stage_full_refine(w);
        return STAGE_SPHERE;
    case STAGE_SPHERE:
        cal_space_moments_stage_sphere(w);
        return STAGE_SPHERE_REFINE;
    case STAGE_SPHERE_REFINE:
        cal_space_moments_stage_sphere_refine(w);
        return STAGE_SELECT;
    case STAGE_SELECT:
        r = cal_space_moments_stage_select(w);
        return (r == CAL_OK) ? STAGE_ROTATION : solved(s, r);
    case STAGE_ROTATION:
        cal_space_moments_stage_rotation(w);
        return STAGE_PREDICT_BEGIN;
    case STAGE_PREDICT_BEGIN:
        cal_space_moments_stage_predict_begin(w);
        return STAGE_PREDICT;
    case STAGE_PREDICT:
        return cal_space_moments_stage_predict(w, CAL_SOLVE_PREDICT_ATTITUDES_PER_STEP) ? STAGE_PREDICT
                                                                                        : STAGE_SPACE_FINISH;
    case STAGE_SPACE_FINISH:
        return solved(s, cal_space_moments_stage_finish(w));
    case STAGE_PLANE:
        return session_plane_begin(s) ? STAGE_PLANE_DECK : STAGE_PLANE_FINISH;
    case STAGE_PLANE_DECK:
        return session_plane_deck_iterate(s) ? STAGE_PLANE_DECK : STAGE_PLANE_DECK_FINISH;
    case STAGE_PLANE_DECK_FINISH:
        return session_plane_deck_finish(s) ? STAGE_PLANE_DECK_PREDICT_BEGIN : STAGE_PLANE_FINISH;
    case STAGE_PLANE_DECK_PREDICT_BEGIN:
        return session_plane_deck_predict_begin(s) ? STAGE_PLANE_DECK_PREDICT_BEGIN : STAGE_PLANE_DECK_PREDICT;
    case STAGE_PLANE_DECK_PREDICT:
        return session_plane_deck_predict(s, CAL_SOLVE_DECK_ATTITUDES_PER_STEP) ? STAGE_PLANE_DECK_PREDICT
                                                                                : STAGE_PLANE_FINISH;
    case STAGE_PLANE_FINISH:
        return solved(s, session_plane_finish(s, model));
    case STAGE_PENDING:
        cal_session_fill_pending_record(s);
        j->index = 0;
        return STAGE_REFERENCE;
    case STAGE_REFERENCE: {
        int to = j->index + CAL_SOLVE_REFERENCE_POINTS_PER_STEP;
        cal_session_reference_points(s, model, j->index, to);
        j->index = to;
        if (to < cal_session_retained_count(s)) {
            return STAGE_REFERENCE;
        }
        cal_session_reference_finish(s);
        return STAGE_DONE;
    }
    default:
        return STAGE_DONE;
    }
}

enum cal_event cal_solve_job_step(struct cal_session *s, const struct compass_model *model)
{
    if (s->state != CAL_SESSION_SOLVING) {
        return CAL_EVENT_NONE;
    }
    s->job.stage = step(s, model);
    if (s->job.stage != STAGE_DONE) {
        return CAL_EVENT_NONE;
    }
    s->job.stage = STAGE_NONE;
    s->state = CAL_SESSION_SOLVED;
    return CAL_EVENT_SOLVED;
}
