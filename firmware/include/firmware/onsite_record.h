/*
 * onsite_record.h — the active on-site calibration as stored in PARAM_AREA_ONSITE.
 */
#ifndef FIRMWARE_ONSITE_RECORD_H
#define FIRMWARE_ONSITE_RECORD_H

#include <stdint.h>

#include "calib/onsite_correction.h"

enum onsite_mode {
    ONSITE_NONE = 0,          /* identity: factory calibration only */
    ONSITE_PLANE_CIRCLE = 1,
    ONSITE_PLANE_POINTS = 2,
    ONSITE_SPACE_POINTS = 3,
    ONSITE_SPACE_ROTATION = 4,
};

struct onsite_record {
    struct onsite_params params;   /* eq. 8 */
    float field_ut;                /* reference |field| for the disturbance flag (0: none) */
    float dip_deg;                 /* reference dip for the disturbance flag */
    float deviation_deg[5];        /* PLANE_POINTS heading deviation A, B, C, D, E */
    float predicted_error_deg;     /* the solve's predicted heading error */
    uint32_t points;               /* points used */
    uint8_t mode;                  /* enum onsite_mode */
    uint8_t has_deviation;
    uint8_t rotation_observed;
    uint8_t level_only;            /* valid near level only (PLANE_* modes) */
};

#define ONSITE_RECORD_KIND 0x0C02u
#define ONSITE_RECORD_VERSION 1u

void onsite_record_none(struct onsite_record *r);
int onsite_record_valid(const struct onsite_record *r);
/* Deviation correction of a heading: α − (A + B sin α + C cos α + D sin 2α + E cos 2α). */
float onsite_record_correct_heading(const struct onsite_record *r, float heading_deg);

#endif
