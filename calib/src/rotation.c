#include "calib/rotation.h"

#include <math.h>

#include "calib/angles.h"
#include "calib/trig.h"

mat3f_t rotation_zyx_deg(vec3f_t angles_deg)
{
    float ca = trig_cosf(angles_deg.x * RAD_PER_DEG), sa = trig_sinf(angles_deg.x * RAD_PER_DEG);
    float cb = trig_cosf(angles_deg.y * RAD_PER_DEG), sb = trig_sinf(angles_deg.y * RAD_PER_DEG);
    float cg = trig_cosf(angles_deg.z * RAD_PER_DEG), sg = trig_sinf(angles_deg.z * RAD_PER_DEG);
    mat3f_t rz = {{{cg, -sg, 0.0f}, {sg, cg, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    mat3f_t ry = {{{cb, 0.0f, sb}, {0.0f, 1.0f, 0.0f}, {-sb, 0.0f, cb}}};
    mat3f_t rx = {{{1.0f, 0.0f, 0.0f}, {0.0f, ca, -sa}, {0.0f, sa, ca}}};
    mat3f_t zy = mat3f_mul(&rz, &ry);
    return mat3f_mul(&zy, &rx);
}

vec3f_t rotation_zyx_angles_deg(const mat3f_t *r)
{
    float beta = asinf(fmaxf(-1.0f, fminf(1.0f, -r->m[2][0])));
    return vec3f(atan2f(r->m[2][1], r->m[2][2]) * DEG_PER_RAD, beta * DEG_PER_RAD,
                 atan2f(r->m[1][0], r->m[0][0]) * DEG_PER_RAD);
}

float rotation_angle_deg(const mat3f_t *r)
{
    float ct = 0.5f * (r->m[0][0] + r->m[1][1] + r->m[2][2] - 1.0f);
    ct = fminf(fmaxf(ct, -1.0f), 1.0f);
    return acosf(ct) * DEG_PER_RAD;
}
