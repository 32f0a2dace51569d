/*
 * compass_model.h — the whole correction chain from a raw sensor sample to the attitude, as
 * one model and one function. Every caller (the main loop, the calibration sessions, the
 * factory session, the CAN output) goes through compass_correct(); none redoes part of it.
 *
 * Frames (ICD §1, seed Fig. 2; names carry them):
 *   sensor  — the compass board's own axes, where the sensors and eqs. 4, 5, 8 live;
 *   carrier — the vehicle's axes: v_carrier = R_carrier_sensor · v_sensor (SET,MOUNT);
 *   level   — the carrier frame levelled by pitch and roll (eq. 2), where heading is taken.
 *
 * The chain:
 *   raw (sensor) → factory eqs. 4 / 5 (sensor) → on-site eq. 8, magnetometer (sensor)
 *   and the on-site accelerometer offset (sensor) → mounting (carrier) → pitch, roll, tilt-compensated heading eqs. 1–3
 *   → heading deviation curve (PLANE_POINTS with references) → magnetic heading.
 */
#ifndef CALIB_COMPASS_MODEL_H
#define CALIB_COMPASS_MODEL_H

#include "calib/attitude.h"
#include "calib/cal_deviation.h"
#include "calib/factory_correction.h"
#include "calib/onsite_correction.h"
#include "calib/vec3.h"

struct compass_model {
    struct factory_params factory;        /* eqs. 4, 5: each sensor's own errors, sensor frame */
    struct factory_extension factory_ext; /* accelerometer → board alignment, temperature drift */
    struct onsite_params onsite_sensor;   /* eq. 8: the carrier's hard/soft iron, sensor frame */
    vec3f_t acc_offset_onsite_sensor_g;   /* on-site accelerometer offset left after eq. 5
                                             (SPACE_POINTS, cal_acc_offset.h): subtracted,
                                             sensor frame; zero when not estimated */
    mat3f_t R_carrier_sensor;             /* mounting rotation, sensor → carrier */
    struct deviation_params deviation;    /* residual heading deviation (not valid: none) */
};

/* Which vectors of a sample are usable (the driver's flags and finiteness). */
enum compass_valid {
    COMPASS_MAG_VALID = 1u << 0,
    COMPASS_ACC_VALID = 1u << 1,
};

/* Every intermediate of one corrected sample. A vector that is not valid is (0, 0, 0) at
 * every stage, so the attitude flags say what is unknown. */
struct compass_reading {
    unsigned valid;                   /* enum compass_valid, as given */
    vec3f_t mag_sensor_ut;            /* factory-corrected (eq. 4), sensor frame: what a
                                         calibration session fits */
    vec3f_t acc_sensor_g;             /* factory-corrected (eq. 5), sensor frame */
    vec3f_t mag_onsite_sensor_ut;     /* + on-site iron correction (eq. 8), sensor frame */
    vec3f_t acc_onsite_sensor_g;      /* − on-site accelerometer offset, sensor frame */
    vec3f_t mag_carrier_ut;           /* fully corrected field, carrier frame */
    vec3f_t acc_carrier_g;            /* corrected gravity, carrier frame */
    struct attitude att;              /* eqs. 1–3 on the carrier vectors (heading before
                                         the deviation curve, att.level_mag level frame) */
    float heading_mag_deg;            /* magnetic heading after the deviation curve, [0, 360) */
    float field_ut;                   /* |mag_carrier_ut| */
    float dip_deg;                    /* dip of the corrected field; NAN when undefined */
};

/* Nominal model: nominal factory parameters, no on-site correction, identity mounting, no
 * deviation curve. O(1). */
void compass_model_nominal(struct compass_model *m);

/* The whole chain from raw sensor-frame readings. O(1), no memory. */
void compass_correct(const struct compass_model *m, vec3f_t mag_raw_sensor_ut, vec3f_t acc_raw_sensor_g,
                     unsigned valid, struct compass_reading *out);

/* The same at a temperature (°C; NAN: none known, the drift is not applied): the factory
 * stage then includes the temperature drift of factory_correction.h. O(1). */
void compass_correct_at(const struct compass_model *m, vec3f_t mag_raw_sensor_ut, vec3f_t acc_raw_sensor_g,
                        float temp_c, unsigned valid, struct compass_reading *out);

/* The chain from factory-corrected sensor-frame vectors (retained calibration points are
 * stored that way): on-site, mounting, attitude, deviation. O(1). */
void compass_correct_from_sensor(const struct compass_model *m, vec3f_t mag_sensor_ut, vec3f_t acc_sensor_g,
                                 unsigned valid, struct compass_reading *out);

/* The same without the on-site correction (iron and accelerometer offset) and the deviation curve: the attitude of what a
 * calibration session collects (it fits the uncorrected field). O(1). */
void compass_correct_uncalibrated(const struct compass_model *m, vec3f_t mag_sensor_ut, vec3f_t acc_sensor_g,
                                  unsigned valid, struct compass_reading *out);

/* The last stage alone: attitude, deviation, field and dip of carrier-frame vectors given
 * by the caller (a low-pass of out->mag_carrier_ut / acc_carrier_g): overwrites out->att
 * and out->heading_mag_deg only; field and dip keep describing the sample itself. O(1). */
void compass_attitude_from_carrier(const struct compass_model *m, vec3f_t mag_carrier_ut, vec3f_t acc_carrier_g,
                                   struct compass_reading *out);

#endif /* CALIB_COMPASS_MODEL_H */
