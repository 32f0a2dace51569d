#include "firmware/factory_session.h"
#include "firmware/factory_solve_job.h"

#include <math.h>
#include <string.h>

#define RAD_TO_DEG 57.29577951308232f

void factory_session_start(struct factory_session *s, enum factory_sensors sensors, float field_ut)
{
    memset(s, 0, sizeof *s);
    s->state = FACTORY_SESSION_COLLECTING;
    s->sensors = sensors;
    s->field_ut = field_ut;
}

void factory_session_abort(struct factory_session *s)
{
    s->state = FACTORY_SESSION_IDLE;
    s->capture.active = 0;
    s->n = 0;
}

int factory_session_point(struct factory_session *s, int has_ref, float pitch_deg, float roll_deg,
                          float heading_deg, uint64_t now_us)
{
    if (s->state != FACTORY_SESSION_COLLECTING || s->capture.active || s->n >= FACTORY_MAX_POSITIONS) {
        return -1;
    }
    memset(&s->capture, 0, sizeof s->capture);
    s->capture.active = 1;
    s->capture.t_start_us = now_us;
    s->capture.ref.has_ref = has_ref;
    s->capture.ref.ref_pitch_deg = pitch_deg;
    s->capture.ref.ref_roll_deg = roll_deg;
    s->capture.ref.ref_heading_deg = heading_deg;
    return 0;
}

static void welford(vec3f_t *mean, vec3f_t *m2, int n, vec3f_t x)
{
    vec3f_t d = vec3f_sub(x, *mean);
    *mean = vec3f_add(*mean, vec3f_scale(d, 1.0f / (float)n));
    vec3f_t d2 = vec3f_sub(x, *mean);
    *m2 = vec3f_add(*m2, vec3f(d.x * d2.x, d.y * d2.y, d.z * d2.z));
}

static float total_std(vec3f_t m2, int n)
{
    return (n > 1) ? sqrtf((m2.x + m2.y + m2.z) / (float)(n - 1)) : 0.0f;
}

/* Did the direction drift between the two halves beyond what noise explains? */
static int drifted(vec3f_t mean, vec3f_t m2, vec3f_t first_sum, int n, int first_n)
{
    int second_n = n - first_n;
    if (first_n < 1 || second_n < 1) {
        return 0;
    }
    vec3f_t a = vec3f_scale(first_sum, 1.0f / (float)first_n);
    vec3f_t b = vec3f_scale(vec3f_sub(vec3f_scale(mean, (float)n), first_sum), 1.0f / (float)second_n);
    float ang = atan2f(vec3f_norm(vec3f_cross(a, b)), vec3f_dot(a, b)) * RAD_TO_DEG;
    float var_axis = (m2.x + m2.y + m2.z) / (3.0f * (float)(n - 1));
    float sigma_deg = sqrtf(2.0f * var_axis * (1.0f / (float)first_n + 1.0f / (float)second_n)) /
                      vec3f_norm(mean) * RAD_TO_DEG;
    return !(ang <= fmaxf(FACTORY_MOVE_MAX_DEG, 4.0f * sigma_deg));
}

static enum factory_event finish_capture(struct factory_session *s)
{
    struct factory_capture *c = &s->capture;
    c->active = 0;
    if (c->n < FACTORY_POINT_MIN_SAMPLES || !vec3f_is_finite(c->mean_mag) || !vec3f_is_finite(c->mean_acc) ||
        !(vec3f_norm(c->mean_acc) > 0.1f) || !(vec3f_norm(c->mean_mag) > 1.0f)) {
        return FACTORY_EVENT_POINT_INVALID;
    }
    if (total_std(c->m2_acc, c->n) > FACTORY_MOVE_ACC_STD_G ||
        total_std(c->m2_mag, c->n) > FACTORY_MOVE_MAG_STD_FRAC * vec3f_norm(c->mean_mag) ||
        drifted(c->mean_mag, c->m2_mag, c->first_mag, c->n, c->first_n) ||
        drifted(c->mean_acc, c->m2_acc, c->first_acc, c->n, c->first_n)) {
        return FACTORY_EVENT_POINT_MOVED;
    }
    struct factory_position *p = &s->pos[s->n++];
    *p = c->ref;
    p->mag_raw_ut = c->mean_mag;
    p->acc_raw_g = c->mean_acc;
    /* A temperature only when every sample had one: a mean of some is not this position's. */
    p->temp_c = (c->temp_n == c->n) ? c->temp_sum / (float)c->temp_n : NAN;
    return FACTORY_EVENT_POINT_DONE;
}

enum factory_event factory_session_sample(struct factory_session *s, uint64_t t_us, vec3f_t mag_raw_ut,
                                          vec3f_t acc_raw_g, float temp_c)
{
    struct factory_capture *c = &s->capture;
    if (s->state != FACTORY_SESSION_COLLECTING || !c->active || !vec3f_is_finite(mag_raw_ut) ||
        !vec3f_is_finite(acc_raw_g)) {
        return FACTORY_EVENT_NONE;
    }
    if (t_us >= c->t_start_us + FACTORY_POINT_CAPTURE_US) {
        return finish_capture(s);
    }
    c->n++;
    welford(&c->mean_mag, &c->m2_mag, c->n, mag_raw_ut);
    welford(&c->mean_acc, &c->m2_acc, c->n, acc_raw_g);
    if (isfinite(temp_c)) {
        c->temp_sum += temp_c;
        c->temp_n++;
    }
    if (t_us < c->t_start_us + FACTORY_POINT_CAPTURE_US / 2u) {
        c->first_mag = vec3f_add(c->first_mag, mag_raw_ut);
        c->first_acc = vec3f_add(c->first_acc, acc_raw_g);
        c->first_n++;
    }
    return FACTORY_EVENT_NONE;
}

enum factory_reason factory_session_end(struct factory_session *s, const struct factory_params *current,
                                        const struct factory_extension *current_ext)
{
    factory_solve_job_start(s, current, current_ext);
    while (factory_solve_job_step(s) != FACTORY_EVENT_SOLVED) {
    }
    return s->result.reason;
}

enum factory_event factory_session_take_event(struct factory_session *s)
{
    enum factory_event ev = s->event;
    s->event = FACTORY_EVENT_NONE;
    return ev;
}
