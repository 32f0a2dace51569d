#include "firmware/cal_session.h"

#include <math.h>
#include <string.h>

#include "calib/attitude.h"
#include "calib/cal_space_moments.h"
#include "firmware/cal_session_plane.h"
#include "firmware/cal_solve_job.h"
#include "firmware/onsite_record.h"
#include "calib/angles.h"


void cal_session_start(struct cal_session *s, enum onsite_mode mode, float expected_field_ut,
                       float expected_dip_deg, uint64_t now_us)
{
    memset(s, 0, sizeof *s);
    s->state = CAL_SESSION_COLLECTING;
    s->mode = mode;
    s->expected_field_ut = (expected_field_ut > 0.0f) ? expected_field_ut : 0.0f;
    s->expected_dip_deg = expected_dip_deg;
    ellipsoid_acc_init(&s->acc, s->expected_field_ut);
    cal_rotation_acc_init(&s->rot_acc, s->expected_field_ut); /* rotation, rolling deck */
    if (mode == ONSITE_PLANE_CIRCLE) {
        ellipse_acc_init(&s->plane_acc, s->expected_field_ut);
        cal_circle_tracker_init(&s->tracker);
        cal_plane_level_acc_init(&s->level_acc);
        cal_deck_hz_est_init(&s->hz_est);
    } else if (mode == ONSITE_PLANE_POINTS) {
        s->plane_points.n = 0;   /* (zeroed above) */
    } else {
        cal_direction_cells_init(&s->cells);
        if (mode == ONSITE_SPACE_POINTS) {
            cal_space_points_init(&s->space_points);
            s->acc_offset.status = CAL_ACC_OFFSET_TOO_FEW;
        }
    }
    cal_quality_reset(&s->result.quality);
    s->next_progress_us = now_us + CAL_PROGRESS_PERIOD_US;
}

void cal_session_abort(struct cal_session *s)
{
    s->state = CAL_SESSION_IDLE;
    s->capture.active = 0;
}

void cal_session_close(struct cal_session *s)
{
    s->state = CAL_SESSION_IDLE;
}

static int is_plane_mode(enum onsite_mode m) { return m == ONSITE_PLANE_CIRCLE || m == ONSITE_PLANE_POINTS; }

/* Points taken so far: the point modes keep them, PLANE_CIRCLE counts the samples in its
 * ellipse moments, SPACE_ROTATION in its ellipsoid moments. */
static int points_taken(const struct cal_session *s)
{
    if (s->mode == ONSITE_PLANE_POINTS) {
        return s->plane_points.n;
    }
    if (s->mode == ONSITE_SPACE_POINTS) {
        return s->space_points.n;
    }
    return (s->mode == ONSITE_PLANE_CIRCLE) ? s->plane_acc.count : s->acc.count;
}

static int is_point_mode(enum onsite_mode m) { return m == ONSITE_SPACE_POINTS || m == ONSITE_PLANE_POINTS; }

int cal_session_point(struct cal_session *s, int has_ref, float ref_heading_deg, uint64_t now_us)
{
    if (s->state != CAL_SESSION_COLLECTING || !is_point_mode(s->mode) || s->capture.active ||
        (s->mode == ONSITE_PLANE_POINTS && s->plane_points.n >= CAL_PLANE_POINTS_MAX) ||
        (s->mode == ONSITE_SPACE_POINTS && s->space_points.n >= CAL_SPACE_POINTS_MAX)) {
        return CAL_FAIL_INVALID_INPUT;
    }
    memset(&s->capture, 0, sizeof s->capture);
    s->capture.active = 1;
    s->capture.t_start_us = now_us;
    s->capture.has_ref = has_ref;
    s->capture.ref_heading_deg = ref_heading_deg;
    return CAL_OK;
}

static void welford(vec3f_t *mean, vec3f_t *m2, int n, vec3f_t x)
{
    vec3f_t d = vec3f_sub(x, *mean);
    *mean = vec3f_add(*mean, vec3f_scale(d, 1.0f / (float)n));
    vec3f_t d2 = vec3f_sub(x, *mean);
    *m2 = vec3f_add(*m2, vec3f(d.x * d2.x, d.y * d2.y, d.z * d2.z));
}

/* Total standard deviation of a Welford accumulation (root of the summed axis variances). */
static float total_std(vec3f_t m2, int n)
{
    return (n > 1) ? sqrtf((m2.x + m2.y + m2.z) / (float)(n - 1)) : 0.0f;
}

/* Angle between two vectors (deg), by atan2 of |a×b| and a·b: accurate for small angles. */
static float angle_between_deg(vec3f_t a, vec3f_t b)
{
    return atan2f(vec3f_norm(vec3f_cross(a, b)), vec3f_dot(a, b)) * DEG_PER_RAD;
}

/* The drift a still board can show between the two half-means through noise alone:
 * CAL_MOVE_DRIFT_SIGMAS σ of the angle between them (two perpendicular axes, each half-mean's variance σ²/n_half), and
 * never below CAL_MOVE_MAX_DEG. */
static float drift_limit_deg(vec3f_t m2, int n, int first_n, vec3f_t mean)
{
    float var_axis = (m2.x + m2.y + m2.z) / (3.0f * (float)(n - 1));
    float len = vec3f_norm(mean);
    if (!(len > 0.0f) || n < 2 || first_n < 1 || first_n >= n) {
        return CAL_MOVE_MAX_DEG;
    }
    float sigma_rad = sqrtf(2.0f * var_axis * (1.0f / (float)first_n + 1.0f / (float)(n - first_n))) / len;
    return fmaxf(CAL_MOVE_MAX_DEG, CAL_MOVE_DRIFT_SIGMAS * sigma_rad * DEG_PER_RAD);
}

static enum cal_event finish_capture(struct cal_session *s, const struct compass_model *model)
{
    struct cal_capture *c = &s->capture;
    c->active = 0;
    if (c->n < CAL_POINT_MIN_SAMPLES || !vec3f_is_finite(c->mean_mag_sensor_ut) ||
        !vec3f_is_finite(c->mean_acc_sensor_g)) {
        return CAL_EVENT_POINT_INVALID;
    }
    float field = vec3f_norm(c->mean_mag_sensor_ut);
    if (total_std(c->m2_acc_sensor, c->n) > CAL_MOVE_ACC_STD_G ||
        total_std(c->m2_mag_sensor, c->n) > CAL_MOVE_MAG_STD_FRAC * field) {
        return CAL_EVENT_POINT_MOVED;
    }
    /* Drift: second-half mean = (n·mean − first-half sum)/(n − first_n). */
    int second_n = c->n - c->first_n;
    if (c->first_n > 0 && second_n > 0) {
        vec3f_t mag2 = vec3f_scale(vec3f_sub(vec3f_scale(c->mean_mag_sensor_ut, (float)c->n), c->first_mag_sensor_ut),
                                   1.0f / (float)second_n);
        vec3f_t acc2 = vec3f_scale(vec3f_sub(vec3f_scale(c->mean_acc_sensor_g, (float)c->n), c->first_acc_sensor_g),
                                   1.0f / (float)second_n);
        vec3f_t mag1 = vec3f_scale(c->first_mag_sensor_ut, 1.0f / (float)c->first_n);
        vec3f_t acc1 = vec3f_scale(c->first_acc_sensor_g, 1.0f / (float)c->first_n);
        if (angle_between_deg(mag1, mag2) > drift_limit_deg(c->m2_mag_sensor, c->n, c->first_n, c->mean_mag_sensor_ut) ||
            angle_between_deg(acc1, acc2) > drift_limit_deg(c->m2_acc_sensor, c->n, c->first_n, c->mean_acc_sensor_g)) {
            return CAL_EVENT_POINT_MOVED;
        }
    }
    if (s->mode == ONSITE_PLANE_POINTS) {
        /* Plane points live in the carrier frame, where "level" is defined. */
        struct compass_reading u;
        compass_correct_uncalibrated(model, c->mean_mag_sensor_ut, c->mean_acc_sensor_g,
                                     COMPASS_MAG_VALID | COMPASS_ACC_VALID, &u);
        struct cal_plane_point_set *p = &s->plane_points;
        if (p->n >= CAL_PLANE_POINTS_MAX || !vec3f_is_finite(u.mag_carrier_ut) || !vec3f_is_finite(u.acc_carrier_g)) {
            return CAL_EVENT_POINT_INVALID;
        }
        p->mag_carrier_ut[p->n] = u.mag_carrier_ut;
        p->acc_carrier_g[p->n] = u.acc_carrier_g;
        p->ref_heading_deg[p->n] = c->has_ref ? c->ref_heading_deg : NAN;
        p->n++;
    } else {
        /* SPACE_POINTS: the point is kept (at most CAL_SPACE_POINTS_MAX); END folds the
         * points into the moments. */
        if (cal_space_points_append(&s->space_points, c->mean_mag_sensor_ut, c->mean_acc_sensor_g) != 0) {
            return CAL_EVENT_POINT_INVALID;
        }
        cal_direction_cells_add(&s->cells, c->mean_mag_sensor_ut, 0.0f);
        s->point_acc_var_sum_g2 += (c->m2_acc_sensor.x + c->m2_acc_sensor.y + c->m2_acc_sensor.z) /
                                   (3.0f * (float)(c->n - 1) * (float)c->n);
    }
    /* The capture's own noise: the variance of its mean, per axis. */
    s->point_var_sum_ut2 += (c->m2_mag_sensor.x + c->m2_mag_sensor.y + c->m2_mag_sensor.z) /
                            (3.0f * (float)(c->n - 1) * (float)c->n);
    if (c->has_ref) {
        s->ref_count++;
    }
    return CAL_EVENT_POINT_DONE;
}

static void rotation_sample(struct cal_session *s, uint64_t t_us, vec3f_t mag_sensor_ut, vec3f_t acc_sensor_g)
{
    float field = vec3f_norm(mag_sensor_ut);
    float scale = (s->expected_field_ut > 0.0f) ? s->expected_field_ut : field;
    float min_step_ut = CAL_ROTATION_MIN_STEP_FRAC * scale;

    /* Every sample that moved far enough feeds the ellipsoid and the coverage cells (the
     * magnetometer does not care about linear acceleration). */
    if (!s->have_last_accepted ||
        vec3f_norm(vec3f_sub(mag_sensor_ut, s->last_accepted_mag_sensor_ut)) >= min_step_ut) {
        if (ellipsoid_acc_add(&s->acc, mag_sensor_ut) == CAL_OK) {
            s->last_accepted_mag_sensor_ut = mag_sensor_ut;
            s->have_last_accepted = 1;
            cal_direction_cells_add(&s->cells, mag_sensor_ut, CAL_CELLS_RECENTRE_FRAC * scale);
        }
    }

    /* Rotation step: every sample as it is (no block averages), into O(1) moments; the
     * |a| gate and the rotation's standard error keep linear acceleration out. */
    (void)t_us;
    (void)cal_rotation_acc_add(&s->rot_acc, mag_sensor_ut, acc_sensor_g);
}

enum cal_event cal_session_sample(struct cal_session *s, uint64_t t_us, const struct compass_reading *r,
                                  const struct compass_model *model)
{
    const vec3f_t mag_sensor_ut = r->mag_sensor_ut, acc_sensor_g = r->acc_sensor_g;
    if (s->state != CAL_SESSION_COLLECTING || !vec3f_is_finite(mag_sensor_ut) || !vec3f_is_finite(acc_sensor_g)) {
        return CAL_EVENT_NONE;
    }
    if (is_point_mode(s->mode)) {
        struct cal_capture *c = &s->capture;
        if (!c->active) {
            return CAL_EVENT_NONE;
        }
        if (t_us >= c->t_start_us + CAL_POINT_CAPTURE_US) {
            return finish_capture(s, model);
        }
        c->n++;
        welford(&c->mean_mag_sensor_ut, &c->m2_mag_sensor, c->n, mag_sensor_ut);
        welford(&c->mean_acc_sensor_g, &c->m2_acc_sensor, c->n, acc_sensor_g);
        if (t_us < c->t_start_us + CAL_POINT_CAPTURE_US / 2u) {
            c->first_mag_sensor_ut = vec3f_add(c->first_mag_sensor_ut, mag_sensor_ut);
            c->first_acc_sensor_g = vec3f_add(c->first_acc_sensor_g, acc_sensor_g);
            c->first_n++;
        }
        return CAL_EVENT_NONE;
    }
    if (s->mode == ONSITE_SPACE_ROTATION) {
        rotation_sample(s, t_us, mag_sensor_ut, acc_sensor_g);
    } else if (s->mode == ONSITE_PLANE_CIRCLE) {
        if (session_plane_circle_sample(s, t_us, r, model)) {
            cal_solve_job_start(s);   /* the main loop steps it; CAL_EVENT_SOLVED at the end */
            return CAL_EVENT_AUTO_END;
        }
    }
    if (t_us >= s->next_progress_us) {
        s->next_progress_us = t_us + CAL_PROGRESS_PERIOD_US;
        return CAL_EVENT_PROGRESS;
    }
    return CAL_EVENT_NONE;
}

int cal_session_points(const struct cal_session *s)
{
    return points_taken(s);
}

float cal_session_coverage_pct(const struct cal_session *s)
{
    if (s->mode == ONSITE_PLANE_CIRCLE) {
        return fminf(100.0f, fabsf(s->tracker.unwrapped_deg) / 3.6f);
    }
    if (s->mode == ONSITE_PLANE_POINTS) {
        return fminf(100.0f, 100.0f * (float)s->plane_points.n / (float)CAL_PLANE_POINTS_FULL);
    }
    /* Field directions about the centre of what was seen, in 24 equal-area cells. */
    return cal_direction_cells_pct(&s->cells);
}

/* The disturbance reference of the pending record. PLANE_POINTS: the corrected field
 * magnitude and dip of its points, each taken through the model the pending record would
 * make (so it is what the main loop will see after SAVE; the points are carrier-frame:
 * v_sensor = Rᵀ·v_carrier), in pieces of points (the job steps them), the sums in s->job.
 * PLANE_CIRCLE: the same means from the turn's moments (session_plane_circle_reference).
 * Space modes: the solve's field and dip (the rotation step's, or its start with R = I), in
 * the corrected frame by construction. */
int cal_session_retained_count(const struct cal_session *s)
{
    return (s->mode == ONSITE_PLANE_POINTS) ? s->plane_points.n : 0;
}

void cal_session_reference_points(struct cal_session *s, const struct compass_model *model, int from, int to)
{
    if (s->mode == ONSITE_PLANE_CIRCLE) {
        struct cal_solve_job *j = &s->job;
        float field_ut, dip_deg;
        if (from == 0 && session_plane_circle_reference(s, model, &field_ut, &dip_deg) == 0) {
            j->field_sum = field_ut;
            j->dip_sum = dip_deg;
            j->ref_n = 1;
        }
        return;
    }
    if (s->mode != ONSITE_PLANE_POINTS) {
        return; /* the solve's own figures (cal_session_reference_finish) */
    }
    struct compass_model pending_model = *model;
    onsite_record_to_model(&s->pending, &pending_model);
    struct cal_solve_job *j = &s->job;
    const struct cal_plane_point_set *p = &s->plane_points;
    for (int i = from; i < to && i < p->n; i++) {
        vec3f_t mag_sensor_ut = mat3f_tmul_vec(&model->R_carrier_sensor, p->mag_carrier_ut[i]);
        vec3f_t acc_sensor_g = mat3f_tmul_vec(&model->R_carrier_sensor, p->acc_carrier_g[i]);
        struct compass_reading c;
        compass_correct_from_sensor(&pending_model, mag_sensor_ut, acc_sensor_g,
                                    COMPASS_MAG_VALID | COMPASS_ACC_VALID, &c);
        if (isfinite(c.dip_deg)) {
            j->field_sum += c.field_ut;
            j->dip_sum += c.dip_deg;
            j->ref_n++;
        }
    }
}

void cal_session_reference_finish(struct cal_session *s)
{
    struct onsite_record *r = &s->pending;
    const struct cal_quality *q = &s->result.quality;
    if (is_plane_mode(s->mode)) {
        const int n = s->job.ref_n;
        r->field_ut = n ? s->job.field_sum / (float)n : 0.0f;
        r->dip_deg = n ? s->job.dip_sum / (float)n : 0.0f;
    } else {
        r->field_ut = q->field_ut;
        r->dip_deg = isfinite(q->dip_deg) ? q->dip_deg : 0.0f;
    }
    if (q->reason == CAL_OK && !onsite_record_valid(r)) {
        /* An OK result is one SAVE can store: a result the boot check would refuse (a
         * figure beyond 180°, a field of 200 µT or more) ends the session here, not at SAVE. */
        s->result.quality.reason = CAL_FAIL_NUMERICAL;
    }
}

void cal_session_fill_pending_record(struct cal_session *s)
{
    struct onsite_record *r = &s->pending;
    const struct cal_quality *q = &s->result.quality;
    onsite_record_none(r);
    r->params = s->result.params;
    r->mode = (uint8_t)s->mode;
    r->points = (uint32_t)q->points_used;
    r->predicted_error_deg = cal_quality_reported_error_deg(q);
    r->rotation_observed = (uint8_t)(q->rotation_observed ? 1 : 0);
    r->level_only = (uint8_t)(q->level_only ? 1 : 0);
    if (s->mode == ONSITE_SPACE_POINTS && s->acc_offset.status == CAL_ACC_OFFSET_ESTIMATED) {
        r->acc_offset_g[0] = s->acc_offset.offset_sensor_g.x;
        r->acc_offset_g[1] = s->acc_offset.offset_sensor_g.y;
        r->acc_offset_g[2] = s->acc_offset.offset_sensor_g.z;
        r->acc_offset_estimated = 1u;
    }
    if (is_plane_mode(s->mode)) {
        session_plane_fill_pending(s);
    }
    s->job.field_sum = 0.0f;
    s->job.dip_sum = 0.0f;
    s->job.ref_n = 0;
}

enum cal_reason cal_session_end(struct cal_session *s, const struct compass_model *model)
{
    cal_solve_job_start(s);
    while (cal_solve_job_step(s, model) != CAL_EVENT_SOLVED) {
    }
    return s->result.quality.reason;
}
