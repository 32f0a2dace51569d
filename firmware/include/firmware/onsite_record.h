/*
 * onsite_record.h — the active on-site calibration as stored in PARAM_AREA_ONSITE.
 */
#ifndef FIRMWARE_ONSITE_RECORD_H
#define FIRMWARE_ONSITE_RECORD_H

#include <stdint.h>

#include "calib/compass_model.h"
#include "calib/onsite_correction.h"

enum onsite_mode {
    ONSITE_NONE = 0,          /* identity: factory calibration only */
    ONSITE_PLANE_CIRCLE = 1,
    ONSITE_PLANE_POINTS = 2,
    ONSITE_SPACE_POINTS = 3,
    ONSITE_SPACE_ROTATION = 4,
};

struct onsite_record {
    struct onsite_params params;   /* eq. 8, applied in the sensor frame (to factory-corrected readings) */
    float field_ut;                /* reference |field| for the disturbance flag (0: none) */
    float dip_deg;                 /* reference dip for the disturbance flag */
    float deviation_deg[5];        /* PLANE_POINTS heading deviation A, B, C, D, E */
    float predicted_error_deg;     /* the solve's predicted heading error */
    uint32_t points;               /* points used */
    uint8_t mode;                  /* enum onsite_mode */
    uint8_t has_deviation;
    uint8_t rotation_observed;
    uint8_t level_only;            /* valid near level only (PLANE_* modes) */
    /* version 2: the on-site accelerometer offset (SPACE_POINTS), subtracted from the
     * factory-corrected accelerometer in the sensor frame; zero when not estimated */
    float acc_offset_g[3];
    uint8_t acc_offset_estimated;  /* 1: acc_offset_g was estimated on site */
};

#define ONSITE_RECORD_KIND 0x0C02u
#define ONSITE_RECORD_VERSION 2u
/* Version 1 is version 2 without the accelerometer offset (its first bytes, same layout). */
#define ONSITE_RECORD_V1_BYTES 88u

void onsite_record_none(struct onsite_record *r);
int onsite_record_valid(const struct onsite_record *r);
/* Put the record's on-site parameters (eq. 8, sensor frame) and deviation curve into a
 * correction model; the model's factory parameters and mounting are left as they are. */
void onsite_record_to_model(const struct onsite_record *r, struct compass_model *model);

#endif
