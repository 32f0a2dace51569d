#include "firmware/onsite_record.h"

#include <math.h>
#include <string.h>

#include "calib/cal_acc_offset.h"
#include "calib/cal_deviation.h"

void onsite_record_none(struct onsite_record *r)
{
    memset(r, 0, sizeof *r);
    onsite_params_identity(&r->params);
    r->mode = ONSITE_NONE;
}

/* Largest element of A a real soft-iron correction has (|A| near 1; the solve refuses axis
 * ratios beyond a few), and most points a session can report. */
#define ONSITE_MAX_A_ELEMENT 10.0f
#define ONSITE_MAX_POINTS 1000000u

/* Exactly what onsite_record_none() writes (CAL,CLEAR stores it), field by field. */
static int is_none_record(const struct onsite_record *r)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (r->params.a.m[i][j] != (i == j ? 1.0f : 0.0f)) {
                return 0;
            }
        }
    }
    if (r->params.c.x != 0.0f || r->params.c.y != 0.0f || r->params.c.z != 0.0f || r->field_ut != 0.0f ||
        r->dip_deg != 0.0f || r->predicted_error_deg != 0.0f) {
        return 0;
    }
    for (int i = 0; i < 5; i++) {
        if (r->deviation_deg[i] != 0.0f) {
            return 0;
        }
    }
    for (int i = 0; i < 3; i++) {
        if (r->acc_offset_g[i] != 0.0f) {
            return 0;
        }
    }
    return r->points == 0u && r->has_deviation == 0u && r->rotation_observed == 0u && r->level_only == 0u &&
           r->acc_offset_estimated == 0u;
}

/* The accelerometer offset: estimated only by SPACE_POINTS, within the solve's own limit,
 * and zero when not estimated. */
static int acc_offset_ok(const struct onsite_record *r)
{
    if (r->acc_offset_estimated > 1 || (r->acc_offset_estimated && r->mode != ONSITE_SPACE_POINTS)) {
        return 0;
    }
    for (int i = 0; i < 3; i++) {
        float b = r->acc_offset_g[i];
        if (!(fabsf(b) <= CAL_ACC_OFFSET_MAX_G) || (!r->acc_offset_estimated && b != 0.0f)) {
            return 0;
        }
    }
    return 1;
}

/* Every field in range, and the fields consistent with the mode (what the session writes):
 * a record is external input, and GET,CAL / INFO print its numbers. */
int onsite_record_valid(const struct onsite_record *r)
{
    if (r->mode > ONSITE_SPACE_ROTATION) {
        return 0;
    }
    if (r->mode == ONSITE_NONE) {
        return is_none_record(r); /* CAL,CLEAR stores exactly this */
    }
    if (!onsite_params_valid(&r->params) || !acc_offset_ok(r) || r->has_deviation > 1 || r->rotation_observed > 1 || r->level_only > 1) {
        return 0;
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (!(fabsf(r->params.a.m[i][j]) <= ONSITE_MAX_A_ELEMENT)) {
                return 0;
            }
        }
    }
    if (!(r->field_ut >= 0.0f && r->field_ut < 200.0f) || !(fabsf(r->dip_deg) <= 90.0f) ||
        !(r->predicted_error_deg >= 0.0f && r->predicted_error_deg <= 180.0f) || r->points > ONSITE_MAX_POINTS) {
        return 0;
    }
    const int plane = (r->mode == ONSITE_PLANE_CIRCLE || r->mode == ONSITE_PLANE_POINTS);
    if (r->level_only != (plane ? 1 : 0) || (plane && r->rotation_observed)) {
        return 0;
    }
    if (r->has_deviation && r->mode != ONSITE_PLANE_POINTS) {
        return 0;
    }
    for (int i = 0; i < 5; i++) {
        float d = r->deviation_deg[i];
        if (!(fabsf(d) < 90.0f) || (!r->has_deviation && d != 0.0f)) {
            return 0;
        }
    }
    return 1;
}

void onsite_record_to_model(const struct onsite_record *r, struct compass_model *model)
{
    const float *d = r->deviation_deg;
    model->onsite_sensor = r->params;
    model->acc_offset_onsite_sensor_g = vec3f(r->acc_offset_g[0], r->acc_offset_g[1], r->acc_offset_g[2]);
    model->deviation = (struct deviation_params){d[0], d[1], d[2], d[3], d[4], r->has_deviation};
}
