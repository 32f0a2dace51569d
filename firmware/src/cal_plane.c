#include "firmware/cal_plane.h"

#include <math.h>

#include "calib/attitude.h"

int cal_plane_circle_sample(struct cal_session *s, vec3f_t mag_ut, vec3f_t acc_g, const mat3f_t *mount)
{
    struct attitude att;
    attitude_compute(mat3f_mul_vec(mount, acc_g), mat3f_mul_vec(mount, mag_ut), &att);
    if (att.flags & (ATT_ACC_INVALID | ATT_MAG_INVALID | ATT_HEADING_UNDEFINED)) {
        return 0;
    }
    s->plane_samples++;
    if (fabsf(att.pitch_deg) > CAL_PLANE_MAX_TILT_DEG || fabsf(att.roll_deg) > CAL_PLANE_MAX_TILT_DEG) {
        s->tilted_samples++;
        return 0;
    }
    if (s->have_last_heading) {
        float step = angle_wrap_180(att.heading_deg - s->last_heading_deg);
        if (fabsf(step) > CAL_PLANE_MAX_STEP_DEG) {
            s->fast_steps++;
        }
        s->turned_deg += step;
    }
    s->last_heading_deg = att.heading_deg;
    s->have_last_heading = 1;
    float scale = (s->expected_field_ut > 0.0f) ? s->expected_field_ut : vec3f_norm(mag_ut);
    cal_point_buffer_offer(&s->points, att.level_mag, mat3f_mul_vec(mount, acc_g),
                           0.5f * CAL_ROTATION_MIN_STEP_FRAC * scale);
    /* A full turn plus a little overlap, so the ends of the circle are both well sampled. */
    return fabsf(s->turned_deg) >= 370.0f;
}

enum cal_reason cal_plane_solve(struct cal_session *s, const mat3f_t *mount)
{
    (void)mount;
    s->result.quality.level_only = 1;
    return CAL_FAIL_NUMERICAL; /* replaced by the 2-D fit */
}

void cal_plane_fill_pending(struct cal_session *s)
{
    s->pending.level_only = 1;
}
