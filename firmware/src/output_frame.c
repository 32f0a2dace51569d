#include "firmware/output_frame.h"

#include <math.h>
#include <string.h>

#include "calib/attitude.h"
#include "calib/angles.h"
#include "calib/trig.h"


void output_accum_reset(struct output_accum *a)
{
    memset(a, 0, sizeof *a);
}

void output_accum_add_attitude(struct output_accum *a, float heading_deg, int heading_valid,
                               float pitch_deg, float roll_deg)
{
    if (heading_valid) {
        a->sum_hs += trig_sinf(heading_deg * RAD_PER_DEG);
        a->sum_hc += trig_cosf(heading_deg * RAD_PER_DEG);
        a->heading_count++;
    }
    a->sum_rs += trig_sinf(roll_deg * RAD_PER_DEG);
    a->sum_rc += trig_cosf(roll_deg * RAD_PER_DEG);
    a->sum_pitch += pitch_deg;
    a->count++;
}

void output_accum_add_raw(struct output_accum *a, vec3f_t mag_raw_sensor_ut, vec3f_t acc_raw_sensor_g)
{
    a->sum_raw_mag_sensor = vec3f_add(a->sum_raw_mag_sensor, mag_raw_sensor_ut);
    a->sum_raw_acc_sensor = vec3f_add(a->sum_raw_acc_sensor, acc_raw_sensor_g);
    a->raw_count++;
}

void output_accum_add_temp(struct output_accum *a, float temp_c)
{
    a->sum_temp += temp_c;
    a->temp_count++;
}

int output_accum_mean(const struct output_accum *a, struct output_frame *f)
{
    if (a->raw_count > 0) {
        float inv = 1.0f / (float)a->raw_count;
        f->raw_mag_sensor_ut = vec3f_scale(a->sum_raw_mag_sensor, inv);
        f->raw_acc_sensor_g = vec3f_scale(a->sum_raw_acc_sensor, inv);
        f->raw_valid = 1;
    }
    if (a->temp_count > 0) {
        f->temp_c = a->sum_temp * (1.0f / (float)a->temp_count);
        f->temp_valid = 1;
    }
    if (a->count == 0) {
        return 0;
    }
    f->pitch_deg = a->sum_pitch / (float)a->count;
    f->roll_deg = angle_wrap_180(atan2f(a->sum_rs, a->sum_rc) * DEG_PER_RAD);
    /* A heading is reported only when most of the interval had one, and the unit vectors
     * did not cancel (a spin through a full turn within one interval has no mean). */
    float resultant = sqrtf(a->sum_hs * a->sum_hs + a->sum_hc * a->sum_hc);
    f->heading_valid = (a->heading_count * 2u > a->count) &&
                       resultant > 0.5f * (float)a->heading_count;
    f->heading_mag_deg = f->heading_valid ? angle_wrap_360(atan2f(a->sum_hs, a->sum_hc) * DEG_PER_RAD) : 0.0f;
    return 1;
}
