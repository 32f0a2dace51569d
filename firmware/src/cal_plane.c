#include "firmware/cal_plane.h"

#include <math.h>
#include <string.h>

#include "calib/attitude.h"

#define RAD_TO_DEG 57.29577951308232f

int cal_plane_circle_sample(struct cal_session *s, vec3f_t mag_ut, vec3f_t acc_g, const mat3f_t *mount)
{
    /* Plane calibrations work in the carrier frame: "level" is the carrier's. */
    vec3f_t mc = mat3f_mul_vec(mount, mag_ut), ac = mat3f_mul_vec(mount, acc_g);
    struct attitude att;
    attitude_compute(ac, mc, &att);
    if (att.flags & (ATT_ACC_INVALID | ATT_MAG_INVALID)) {
        return 0;
    }
    unsigned flags = cal_circle_tracker_add(&s->tracker, att.level_mag.x, att.level_mag.y, att.pitch_deg,
                                            att.roll_deg, CAL_PLANE_TILT_LIMIT_DEG);
    if (!(flags & CIRCLE_TILTED) && ellipse_acc_add(&s->plane_acc, att.level_mag.x, att.level_mag.y) == CAL_OK) {
        float scale = (s->expected_field_ut > 0.0f) ? s->expected_field_ut : vec3f_norm(mc);
        cal_point_buffer_offer(&s->points, mc, ac, 0.5f * CAL_ROTATION_MIN_STEP_FRAC * scale);
    }
    return (flags & CIRCLE_COMPLETE) != 0;
}

static void plane_options(const struct cal_session *s, struct cal_plane_options *opt)
{
    cal_plane_options_default(opt);
    if (s->expected_field_ut > 0.0f) {
        opt->expected_field_ut = s->expected_field_ut;
        opt->expected_dip_deg = s->expected_dip_deg;
    }
}

/* The plane solvers return eq. 8 in the frame they were given (the carrier's); the device
 * applies eq. 8 in the sensor frame: A_s = Mᵀ·A·M, c_s = Mᵀ·c. */
static void to_sensor_frame(struct onsite_params *p, const mat3f_t *mount)
{
    mat3f_t mt = mat3f_transpose(mount);
    mat3f_t am = mat3f_mul(&p->a, mount);
    p->a = mat3f_mul(&mt, &am);
    p->c = mat3f_mul_vec(&mt, p->c);
}

static enum cal_reason circle_solve(struct cal_session *s)
{
    const struct cal_circle_tracker *t = &s->tracker;
    struct cal_quality *q = &s->result.quality;
    q->points_used = t->samples;
    q->level_only = 1;
    q->coverage_pct = fminf(100.0f, fabsf(t->unwrapped_deg) / 3.6f);
    const int seen = t->samples + t->tilted;
    if (seen > 0 && (float)t->tilted > CAL_PLANE_MAX_BAD_SHARE * (float)seen) {
        return CAL_FAIL_NOT_LEVEL;
    }
    if (t->too_fast > 0 && t->max_step_deg > CAL_PLANE_MAX_STEP_DEG) {
        return CAL_FAIL_TOO_FAST;
    }
    /* At END the turn may be just short of 360° (the tracker counts chords, so it lags by
     * one chord of a few degrees); the solver's own heading-gap test (≤ 30°) decides the
     * rest. Automatic END comes at a full 360°. */
    if (fabsf(t->unwrapped_deg) < CAL_PLANE_END_MIN_TURN_DEG) {
        return CAL_FAIL_INCOMPLETE_TURN;
    }
    struct cal_plane_options opt;
    plane_options(s, &opt);
    return cal_plane_circle_solve(&s->plane_acc, s->points.mag_ut, s->points.acc_g, s->points.n, &opt,
                                  &s->result);
}

/* PLANE_POINTS with reference headings. With 5 or more points the field is corrected first
 * (the 2-D fit, exact for hard and soft iron at level); the deviation curve then carries
 * only what no field correction can see, the constant mounting offset A, and what is left.
 * With 4 points (or when the 2-D fit is not possible) the curve carries everything: the
 * classical compass swing on the factory-corrected headings. */
static enum cal_reason deviation_solve(struct cal_session *s)
{
    float measured[CAL_POINT_BUFFER_MAX];
    struct cal_quality *q = &s->result.quality;
    onsite_params_identity(&s->result.params);
    if (s->points.n >= 5) {
        static struct cal_result field_fit; /* large: kept off the stack */
        struct cal_plane_options opt;
        plane_options(s, &opt);
        if (cal_plane_points_solve(s->points.mag_ut, s->points.acc_g, s->points.n, &opt, &field_fit) == CAL_OK) {
            s->result.params = field_fit.params;
            q->residual_rms_ut = field_fit.quality.residual_rms_ut;
            q->residual_pct = field_fit.quality.residual_pct;
        }
    }
    float field_sum = 0.0f;
    for (int i = 0; i < s->points.n; i++) {
        vec3f_t m = onsite_apply(&s->result.params, s->points.mag_ut[i]);
        struct attitude att;
        attitude_compute(s->points.acc_g[i], m, &att);
        if (fabsf(att.pitch_deg) > CAL_PLANE_TILT_LIMIT_DEG || fabsf(att.roll_deg) > CAL_PLANE_TILT_LIMIT_DEG) {
            return CAL_FAIL_NOT_LEVEL;
        }
        if (att.flags & ATT_HEADING_UNDEFINED) {
            return CAL_FAIL_INVALID_INPUT;
        }
        measured[i] = att.heading_deg;
        field_sum += vec3f_norm(m);
    }
    float rms = NAN;
    enum cal_reason why = cal_deviation_fit(measured, s->ref_heading_deg, s->points.n, &s->deviation, &rms);
    q->points_used = s->points.n;
    q->level_only = 1;
    q->heading_error_deg = rms;
    q->field_ut = s->points.n ? field_sum / (float)s->points.n : 0.0f;
    return why;
}

enum cal_reason cal_plane_solve(struct cal_session *s, const mat3f_t *mount)
{
    enum cal_reason why;
    s->deviation.valid = 0;
    if (s->mode == ONSITE_PLANE_CIRCLE) {
        why = circle_solve(s);
    } else if (s->ref_count > 0) {
        /* References on some points only: ambiguous, refuse rather than guess. */
        why = (s->ref_count == s->points.n) ? deviation_solve(s) : CAL_FAIL_INVALID_INPUT;
    } else {
        struct cal_plane_options opt;
        plane_options(s, &opt);
        why = cal_plane_points_solve(s->points.mag_ut, s->points.acc_g, s->points.n, &opt, &s->result);
    }
    s->result.quality.level_only = 1;
    if (why == CAL_OK) {
        to_sensor_frame(&s->result.params, mount);
        if (!onsite_params_valid(&s->result.params)) {
            why = CAL_FAIL_NUMERICAL;
        }
    }
    return why;
}

void cal_plane_fill_pending(struct cal_session *s)
{
    struct onsite_record *r = &s->pending;
    r->level_only = 1;
    r->rotation_observed = 0;
    if (s->deviation.valid) {
        const struct deviation_params *d = &s->deviation;
        r->has_deviation = 1;
        r->deviation_deg[0] = d->a;
        r->deviation_deg[1] = d->b;
        r->deviation_deg[2] = d->c;
        r->deviation_deg[3] = d->d;
        r->deviation_deg[4] = d->e;
    }
    /* Disturbance reference: the corrected field magnitude and dip of the retained
     * (carrier-frame) points. */
    float f_sum = 0.0f, dip_sum = 0.0f;
    int n = 0;
    for (int i = 0; i < s->points.n; i++) {
        vec3f_t b = onsite_apply(&s->result.params, s->points.mag_ut[i]);
        float nb = vec3f_norm(b), na = vec3f_norm(s->points.acc_g[i]);
        if (nb > 0.0f && na > 0.0f) {
            f_sum += nb;
            dip_sum += asinf(fmaxf(-1.0f, fminf(1.0f, vec3f_dot(b, s->points.acc_g[i]) / (nb * na)))) * RAD_TO_DEG;
            n++;
        }
    }
    r->field_ut = n ? f_sum / (float)n : 0.0f;
    r->dip_deg = n ? dip_sum / (float)n : 0.0f;
}
