#include "calib/factory_correction.h"

#include <math.h>

#include "calib/rotation.h"
#include "calib/trig.h"

void factory_params_nominal(struct factory_params *p)
{
    const struct factory_axis_params nominal = {
        .gain = {1.0f, 1.0f, 1.0f}, .offset = {0.0f, 0.0f, 0.0f}, .nonorth_rad = {0.0f, 0.0f, 0.0f}};
    p->mag = nominal;
    p->acc = nominal;
    p->mag_to_acc = mat3f_identity();
}

mat3f_t factory_nonorth_matrix(vec3f_t t)
{
    float ca = trig_cosf(t.x), sa = trig_sinf(t.x);
    float cb = trig_cosf(t.y), sb = trig_sinf(t.y);
    float cc = trig_cosf(t.z), sc = trig_sinf(t.z);
    mat3f_t m = {{{ca * cc, 0.0f, 0.0f}, {ca * sc, cb, 0.0f}, {sa, sb, 1.0f}}};
    return m;
}

vec3f_t factory_apply_axis(const struct factory_axis_params *p, vec3f_t raw)
{
    vec3f_t scaled = vec3f(p->gain.x * raw.x + p->offset.x, p->gain.y * raw.y + p->offset.y,
                           p->gain.z * raw.z + p->offset.z);
    mat3f_t t = factory_nonorth_matrix(p->nonorth_rad);
    return mat3f_mul_vec(&t, scaled);
}

vec3f_t factory_apply_mag(const struct factory_params *p, vec3f_t raw_ut)
{
    vec3f_t m = factory_apply_axis(&p->mag, raw_ut);
    return mat3f_mul_vec(&p->mag_to_acc, m);
}

vec3f_t factory_apply_acc(const struct factory_params *p, vec3f_t raw_g)
{
    return factory_apply_axis(&p->acc, raw_g);
}

static int axis_params_valid(const struct factory_axis_params *a, float max_offset)
{
    const float max_angle_rad = 10.0f * 3.14159265f / 180.0f;
    const float g[3] = {a->gain.x, a->gain.y, a->gain.z};
    const float o[3] = {a->offset.x, a->offset.y, a->offset.z};
    const float t[3] = {a->nonorth_rad.x, a->nonorth_rad.y, a->nonorth_rad.z};
    for (int i = 0; i < 3; i++) {
        /* Written as !(in range) so that NaN fails too. */
        if (!(g[i] >= 0.5f && g[i] <= 2.0f) || !(fabsf(o[i]) < max_offset) ||
            !(fabsf(t[i]) < max_angle_rad)) {
            return 0;
        }
    }
    return 1;
}

int factory_params_valid(const struct factory_params *p)
{
    if (!axis_params_valid(&p->mag, 200.0f) || !axis_params_valid(&p->acc, 0.5f)) {
        return 0;
    }
    /* The alignment must be a rotation: R Rᵀ = I within float tolerance, det +1. */
    mat3f_t rt = mat3f_transpose(&p->mag_to_acc);
    mat3f_t prod = mat3f_mul(&p->mag_to_acc, &rt);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            float want = (i == j) ? 1.0f : 0.0f;
            if (!(fabsf(prod.m[i][j] - want) < 1e-3f)) {
                return 0;
            }
        }
    }
    return mat3f_det(&p->mag_to_acc) > 0.0f;
}

void factory_extension_nominal(struct factory_extension *e)
{
    const struct factory_extension zero = {{0.0f, 0.0f, 0.0f}, 0.0f, {{0, 0, 0}, {0, 0, 0}}, {{0, 0, 0}, {0, 0, 0}}};
    *e = zero;
}

static int vec_below(vec3f_t v, float limit)
{
    /* !(x < limit) so that NaN fails too */
    return fabsf(v.x) < limit && fabsf(v.y) < limit && fabsf(v.z) < limit;
}

int factory_extension_valid(const struct factory_extension *e)
{
    const float max_angle_rad = 10.0f * 3.14159265f / 180.0f;
    if (!vec_below(e->acc_align_rad, max_angle_rad) || !(e->ref_temp_c >= -40.0f && e->ref_temp_c <= 85.0f)) {
        return 0;
    }
    return vec_below(e->mag.gain_per_c, 1e-3f) && vec_below(e->acc.gain_per_c, 1e-3f) &&
           vec_below(e->mag.offset_per_c, 1.0f) && vec_below(e->acc.offset_per_c, 0.005f);
}

/* Radian wrappers of the one ZYX convention (rotation.h), as stored in the extension. */
mat3f_t factory_rotation_zyx(vec3f_t a)
{
    return rotation_zyx_deg(vec3f_scale(a, 57.29577951308232f));
}

vec3f_t factory_rotation_zyx_angles(const mat3f_t *r)
{
    return vec3f_scale(rotation_zyx_angles_deg(r), 0.017453292519943295f);
}

float factory_drift_dt_c(const struct factory_extension *e, float temp_c)
{
    if (!isfinite(temp_c)) {
        return 0.0f;
    }
    return fmaxf(-FACTORY_DRIFT_MAX_DT_C, fminf(FACTORY_DRIFT_MAX_DT_C, temp_c - e->ref_temp_c));
}

vec3f_t factory_apply_axis_at(const struct factory_axis_params *p, const struct factory_axis_drift *d,
                              float dt_c, vec3f_t raw)
{
    vec3f_t scaled = vec3f(p->gain.x * (1.0f + d->gain_per_c.x * dt_c) * raw.x + p->offset.x + d->offset_per_c.x * dt_c,
                           p->gain.y * (1.0f + d->gain_per_c.y * dt_c) * raw.y + p->offset.y + d->offset_per_c.y * dt_c,
                           p->gain.z * (1.0f + d->gain_per_c.z * dt_c) * raw.z + p->offset.z + d->offset_per_c.z * dt_c);
    mat3f_t t = factory_nonorth_matrix(p->nonorth_rad);
    return mat3f_mul_vec(&t, scaled);
}

vec3f_t factory_apply_mag_at(const struct factory_params *p, const struct factory_extension *e,
                             vec3f_t raw_ut, float temp_c)
{
    vec3f_t m = factory_apply_axis_at(&p->mag, &e->mag, factory_drift_dt_c(e, temp_c), raw_ut);
    mat3f_t rab = factory_rotation_zyx(e->acc_align_rad);
    mat3f_t r = mat3f_mul(&rab, &p->mag_to_acc);
    return mat3f_mul_vec(&r, m);
}

vec3f_t factory_apply_acc_at(const struct factory_params *p, const struct factory_extension *e,
                             vec3f_t raw_g, float temp_c)
{
    vec3f_t a = factory_apply_axis_at(&p->acc, &e->acc, factory_drift_dt_c(e, temp_c), raw_g);
    mat3f_t rab = factory_rotation_zyx(e->acc_align_rad);
    return mat3f_mul_vec(&rab, a);
}
