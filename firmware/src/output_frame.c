#include "firmware/output_frame.h"

#include <math.h>
#include <string.h>

#include "calib/attitude.h"

#define DEG_TO_RAD 0.017453292519943295f
#define RAD_TO_DEG 57.29577951308232f

void output_accum_reset(struct output_accum *a)
{
    memset(a, 0, sizeof *a);
}

void output_accum_add_attitude(struct output_accum *a, float heading_deg, int heading_valid,
                               float pitch_deg, float roll_deg)
{
    if (heading_valid) {
        a->sum_hs += sinf(heading_deg * DEG_TO_RAD);
        a->sum_hc += cosf(heading_deg * DEG_TO_RAD);
        a->heading_count++;
    }
    a->sum_rs += sinf(roll_deg * DEG_TO_RAD);
    a->sum_rc += cosf(roll_deg * DEG_TO_RAD);
    a->sum_pitch += pitch_deg;
    a->count++;
}

void output_accum_add_raw(struct output_accum *a, vec3f_t mag_ut, vec3f_t acc_g, float temp_c)
{
    a->sum_raw_mag = vec3f_add(a->sum_raw_mag, mag_ut);
    a->sum_raw_acc = vec3f_add(a->sum_raw_acc, acc_g);
    a->sum_temp += temp_c;
    a->raw_count++;
}

int output_accum_mean(const struct output_accum *a, struct output_frame *f)
{
    if (a->raw_count > 0) {
        float inv = 1.0f / (float)a->raw_count;
        f->raw_mag_ut = vec3f_scale(a->sum_raw_mag, inv);
        f->raw_acc_g = vec3f_scale(a->sum_raw_acc, inv);
        f->temp_c = a->sum_temp * inv;
        f->raw_valid = 1;
    }
    if (a->count == 0) {
        return 0;
    }
    f->pitch_deg = a->sum_pitch / (float)a->count;
    f->roll_deg = angle_wrap_180(atan2f(a->sum_rs, a->sum_rc) * RAD_TO_DEG);
    /* A heading is reported only when most of the interval had one, and the unit vectors
     * did not cancel (a spin through a full turn within one interval has no mean). */
    float resultant = sqrtf(a->sum_hs * a->sum_hs + a->sum_hc * a->sum_hc);
    f->heading_valid = (a->heading_count * 2u > a->count) &&
                       resultant > 0.5f * (float)a->heading_count;
    f->heading_mag_deg = f->heading_valid ? angle_wrap_360(atan2f(a->sum_hs, a->sum_hc) * RAD_TO_DEG) : 0.0f;
    return 1;
}
