#include "calib/attitude.h"
#include "calib/angles.h"

#include <math.h>
#include "calib/trig.h"


float angle_wrap_360(float deg)
{
    if (!isfinite(deg)) {
        return 0.0f;
    }
    float r = fmodf(deg, 360.0f);
    if (r < 0.0f) {
        r += 360.0f;
    }
    /* fmodf of a tiny negative number plus 360 can round to exactly 360. */
    return (r >= 360.0f) ? 0.0f : r;
}

float angle_wrap_180(float deg)
{
    float r = angle_wrap_360(deg);
    return (r > 180.0f) ? r - 360.0f : r;
}

/* Length of a finite vector, divided by its largest component first so that the squares
 * neither overflow (1e30) nor underflow; inf when the length itself exceeds float range. */
static float scaled_norm(vec3f_t v)
{
    float m = fmaxf(fabsf(v.x), fmaxf(fabsf(v.y), fabsf(v.z)));
    if (!(m > 0.0f)) {
        return 0.0f;
    }
    return m * vec3f_norm(vec3f_scale(v, 1.0f / m));
}

void attitude_compute(vec3f_t acc, vec3f_t mag, struct attitude *out)
{
    out->flags = 0;
    out->heading_deg = 0.0f;
    out->pitch_deg = 0.0f;
    out->roll_deg = 0.0f;
    out->level_mag = vec3f(0.0f, 0.0f, 0.0f);

    float acc_norm = vec3f_is_finite(acc) ? scaled_norm(acc) : 0.0f;
    if (!(acc_norm > 1e-6f) || !isfinite(acc_norm)) {
        out->flags |= ATT_ACC_INVALID;
    }
    float mag_norm = vec3f_is_finite(mag) ? scaled_norm(mag) : 0.0f;
    if (!(mag_norm > 1e-6f) || !isfinite(mag_norm)) {
        out->flags |= ATT_MAG_INVALID | ATT_HEADING_UNDEFINED;
    }
    if (out->flags & ATT_ACC_INVALID) {
        out->flags |= ATT_HEADING_UNDEFINED;
        return;
    }

    /* Normalise first: only the direction matters, and it keeps squares far from overflow. */
    vec3f_t g = vec3f_scale(acc, 1.0f / acc_norm);
    float gbc = sqrtf(g.y * g.y + g.z * g.z);
    /* atan2 form of eq. 1: identical to −atan(Ga/√(Gb²+Gc²)) and finite at ±90°. */
    float beta = atan2f(-g.x, gbc);
    float gamma = atan2f(g.y, g.z);
    out->pitch_deg = beta * DEG_PER_RAD;
    out->roll_deg = angle_wrap_180(gamma * DEG_PER_RAD);
    if (fabsf(out->pitch_deg) > ATTITUDE_VERTICAL_LIMIT_DEG) {
        out->flags |= ATT_NEAR_VERTICAL | ATT_HEADING_UNDEFINED;
    }
    if (out->flags & ATT_MAG_INVALID) {
        return;
    }

    /* Eq. 2: M2 = Ry(β)·Rx(γ)·M1, on the unit field so that huge readings cannot
     * overflow the squares below. */
    vec3f_t mu = vec3f_scale(mag, 1.0f / mag_norm);
    float cb = trig_cosf(beta), sb = trig_sinf(beta), cg = trig_cosf(gamma), sg = trig_sinf(gamma);
    float my1 = cg * mu.y - sg * mu.z;
    float mz1 = sg * mu.y + cg * mu.z;
    vec3f_t m2 = vec3f(cb * mu.x + sb * mz1, my1, -sb * mu.x + cb * mz1);
    out->level_mag = vec3f_scale(m2, mag_norm);

    /* A horizontal field below 0.1 % of the total (within ~0.06° of a magnetic pole, or a
     * vertical mounting error) has no usable direction. */
    float horiz = sqrtf(m2.x * m2.x + m2.y * m2.y);
    if (!(horiz > 1e-3f)) {
        out->flags |= ATT_HEADING_UNDEFINED;
        return;
    }
    out->heading_deg = angle_wrap_360(-atan2f(m2.y, m2.x) * DEG_PER_RAD);
}
