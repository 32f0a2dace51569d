#include "firmware/onsite_record.h"

#include <math.h>
#include <string.h>

#include "calib/attitude.h"

void onsite_record_none(struct onsite_record *r)
{
    memset(r, 0, sizeof *r);
    onsite_params_identity(&r->params);
    r->mode = ONSITE_NONE;
}

int onsite_record_valid(const struct onsite_record *r)
{
    if (r->mode > ONSITE_SPACE_ROTATION || r->has_deviation > 1 || !onsite_params_valid(&r->params)) {
        return 0;
    }
    if (!(r->field_ut >= 0.0f && r->field_ut < 200.0f) || !(fabsf(r->dip_deg) <= 90.0f)) {
        return 0;
    }
    for (int i = 0; i < 5; i++) {
        if (!(fabsf(r->deviation_deg[i]) < 90.0f)) {
            return 0;
        }
    }
    return 1;
}

float onsite_record_correct_heading(const struct onsite_record *r, float heading_deg)
{
    if (!r->has_deviation) {
        return heading_deg;
    }
    const float *d = r->deviation_deg;
    float a = heading_deg * 0.017453292519943295f;
    float dev = d[0] + d[1] * sinf(a) + d[2] * cosf(a) + d[3] * sinf(2.0f * a) + d[4] * cosf(2.0f * a);
    return angle_wrap_360(heading_deg - dev);
}
