#include "calib/cal_quality.h"
#include "calib/angles.h"

#include <math.h>


static const char *const reason_names[CAL_REASON_COUNT] = {
    "OK", "TOO_FEW_POINTS", "COPLANAR", "NOT_ELLIPSOID", "FIELD_IMPLAUSIBLE",
    "RESIDUAL_TOO_LARGE", "SOFT_IRON_IMPLAUSIBLE", "NUMERICAL", "POOR_COVERAGE",
    "NOT_LEVEL", "INVALID_INPUT", "INCOMPLETE_TURN", "TOO_FAST",
    "ACCELERATION",
};

static const char *const reason_advice[CAL_REASON_COUNT] = {
    "calibration usable",
    "collect more points",
    "tilt and turn the carrier through more attitudes",
    "data do not describe a distorted sphere: check for moving iron or currents",
    "field strength off: check location, nearby iron, expected field setting",
    "readings scatter too much: hold still, keep away from moving iron",
    "distortion too strong: move the compass away from iron",
    "numerical failure: repeat the calibration",
    "turn the full circle / cover more directions",
    "keep the carrier level during a plane calibration",
    "invalid sample or argument",
    "turn the carrier through a full circle before END",
    "turn more slowly: at least 12 samples per revolution",
    "calibrate in calmer water or nearer the roll centre",
};

/* Through unsigned: the enum's underlying type differs between ABIs (ARM: unsigned). */
const char *cal_reason_name(enum cal_reason reason)
{
    unsigned idx = (unsigned)reason;
    return (idx < (unsigned)CAL_REASON_COUNT) ? reason_names[idx] : "UNKNOWN";
}

const char *cal_reason_advice(enum cal_reason reason)
{
    unsigned idx = (unsigned)reason;
    return (idx < (unsigned)CAL_REASON_COUNT) ? reason_advice[idx] : "unknown reason";
}

void cal_quality_reset(struct cal_quality *q)
{
    q->reason = CAL_FAIL_NUMERICAL;
    q->points_used = 0;
    q->points_refined = 0;
    q->field_ut = NAN;
    q->residual_rms_ut = NAN;
    q->residual_pct = NAN;
    q->coverage_pct = NAN;
    q->spread_ratio = NAN;
    q->dip_deg = NAN;
    q->rotation_observed = 0;
    q->heading_error_deg = NAN;
    q->heading_error_max_deg = NAN;
    q->assumed_error_deg = NAN;
    q->level_only = 0;
    q->hard_iron_only = 0;
}

float cal_heading_error_from_residual_deg(float residual_rms_ut, int points_used, int fit_dof, int n_params,
                                          float horiz_field_ut)
{
    if (!(residual_rms_ut >= 0.0f) || points_used <= 0 || n_params <= 0 || !(horiz_field_ut > 0.0f)) {
        return NAN;
    }
    int dof = points_used - fit_dof;
    float sigma = residual_rms_ut * sqrtf((float)points_used / (float)(dof > 1 ? dof : 1));
    float ratio = (float)n_params / (float)points_used;
    return DEG_PER_RAD * sigma / horiz_field_ut * sqrtf(ratio);
}

float cal_quality_reported_error_deg(const struct cal_quality *q)
{
    return isfinite(q->heading_error_max_deg) ? q->heading_error_max_deg : q->heading_error_deg;
}
