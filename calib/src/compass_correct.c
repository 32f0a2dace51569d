#include "calib/compass_model.h"

#include <math.h>

#include "calib/field_geometry.h"

void compass_model_nominal(struct compass_model *m)
{
    factory_params_nominal(&m->factory);
    factory_extension_nominal(&m->factory_ext);
    onsite_params_identity(&m->onsite_sensor);
    m->acc_offset_onsite_sensor_g = vec3f(0.0f, 0.0f, 0.0f);
    m->R_carrier_sensor = mat3f_identity();
    m->deviation = (struct deviation_params){0};
}

void compass_attitude_from_carrier(const struct compass_model *m, vec3f_t mag_carrier_ut, vec3f_t acc_carrier_g,
                                   struct compass_reading *out)
{
    attitude_compute(acc_carrier_g, mag_carrier_ut, &out->att);
    out->heading_mag_deg = cal_deviation_apply(&m->deviation, out->att.heading_deg);
}

static void correct_after_factory(const struct compass_model *m, vec3f_t mag_sensor_ut, vec3f_t acc_sensor_g,
                                  unsigned valid, int calibrated, struct compass_reading *out)
{
    const vec3f_t zero = vec3f(0.0f, 0.0f, 0.0f);
    out->valid = valid;
    out->mag_sensor_ut = (valid & COMPASS_MAG_VALID) ? mag_sensor_ut : zero;
    out->acc_sensor_g = (valid & COMPASS_ACC_VALID) ? acc_sensor_g : zero;
    if (!(valid & COMPASS_MAG_VALID)) {
        out->mag_onsite_sensor_ut = zero;
    } else if (calibrated) {
        out->mag_onsite_sensor_ut = onsite_apply(&m->onsite_sensor, out->mag_sensor_ut);
    } else {
        out->mag_onsite_sensor_ut = out->mag_sensor_ut;
    }
    /* The on-site accelerometer offset: after the factory stage, in the sensor frame. */
    out->acc_onsite_sensor_g = ((valid & COMPASS_ACC_VALID) && calibrated)
                                   ? vec3f_sub(out->acc_sensor_g, m->acc_offset_onsite_sensor_g)
                                   : out->acc_sensor_g;
    out->mag_carrier_ut = mat3f_mul_vec(&m->R_carrier_sensor, out->mag_onsite_sensor_ut);
    out->acc_carrier_g = mat3f_mul_vec(&m->R_carrier_sensor, out->acc_onsite_sensor_g);
    attitude_compute(out->acc_carrier_g, out->mag_carrier_ut, &out->att);
    out->heading_mag_deg =
        calibrated ? cal_deviation_apply(&m->deviation, out->att.heading_deg) : out->att.heading_deg;
    out->field_ut = vec3f_norm(out->mag_carrier_ut);
    out->dip_deg = field_dip_deg(out->mag_carrier_ut, out->acc_carrier_g);
}

void compass_correct_from_sensor(const struct compass_model *m, vec3f_t mag_sensor_ut, vec3f_t acc_sensor_g,
                                 unsigned valid, struct compass_reading *out)
{
    correct_after_factory(m, mag_sensor_ut, acc_sensor_g, valid, 1, out);
}

void compass_correct_uncalibrated(const struct compass_model *m, vec3f_t mag_sensor_ut, vec3f_t acc_sensor_g,
                                  unsigned valid, struct compass_reading *out)
{
    correct_after_factory(m, mag_sensor_ut, acc_sensor_g, valid, 0, out);
}

void compass_correct_at(const struct compass_model *m, vec3f_t mag_raw_sensor_ut, vec3f_t acc_raw_sensor_g,
                        float temp_c, unsigned valid, struct compass_reading *out)
{
    vec3f_t mag_sensor_ut = (valid & COMPASS_MAG_VALID)
                                ? factory_apply_mag_at(&m->factory, &m->factory_ext, mag_raw_sensor_ut, temp_c)
                                : vec3f(0.0f, 0.0f, 0.0f);
    vec3f_t acc_sensor_g = (valid & COMPASS_ACC_VALID)
                               ? factory_apply_acc_at(&m->factory, &m->factory_ext, acc_raw_sensor_g, temp_c)
                               : vec3f(0.0f, 0.0f, 0.0f);
    correct_after_factory(m, mag_sensor_ut, acc_sensor_g, valid, 1, out);
}

void compass_correct(const struct compass_model *m, vec3f_t mag_raw_sensor_ut, vec3f_t acc_raw_sensor_g,
                     unsigned valid, struct compass_reading *out)
{
    compass_correct_at(m, mag_raw_sensor_ut, acc_raw_sensor_g, NAN, valid, out);
}
