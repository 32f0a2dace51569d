/* Dip-invariant recovery of the rotation left free by the ellipsoid fit. */
#include "calib/cal_rotation.h"
#include "calib/linalg.h"
#include "calib/rotation.h"
#include "calib/angles.h"

#include <math.h>
#include <string.h>
#include "calib/trig.h"

#define MAX_ITER 10

mat3f_t cal_rotation_from_vector(vec3f_t w)
{
    float th = vec3f_norm(w);
    mat3f_t r = mat3f_identity();
    if (!(th > 0.0f)) {
        return r;
    }
    vec3f_t k = vec3f_scale(w, 1.0f / th);
    float c = trig_cosf(th), s = trig_sinf(th), v = 1.0f - c;
    r.m[0][0] = c + k.x * k.x * v;
    r.m[0][1] = k.x * k.y * v - k.z * s;
    r.m[0][2] = k.x * k.z * v + k.y * s;
    r.m[1][0] = k.y * k.x * v + k.z * s;
    r.m[1][1] = c + k.y * k.y * v;
    r.m[1][2] = k.y * k.z * v - k.x * s;
    r.m[2][0] = k.z * k.x * v - k.y * s;
    r.m[2][1] = k.z * k.y * v + k.x * s;
    r.m[2][2] = c + k.z * k.z * v;
    return r;
}

/* Normal equations of the 4 parameters (δ, s) at the current R, dip residuals' RMS. */
static vec3f_t unit(vec3f_t v)
{
    return vec3f_scale(v, 1.0f / vec3f_norm(v));
}

struct points {
    const mat3f_t *w;   /* NULL: identity */
    vec3f_t h;
    const vec3f_t *m;
    const vec3f_t *acc;
    vec3f_t acc_offset;   /* subtracted from every acc (on-site accelerometer offset) */
};

static vec3f_t gravity(const struct points *p, int i)
{
    return vec3f_sub(p->acc[i], p->acc_offset);
}

static vec3f_t corrected(const struct points *p, int i)
{
    return p->w ? mat3f_mul_vec(p->w, vec3f_sub(p->m[i], p->h)) : p->m[i];
}

/* Correcting and normalising on the fly costs a few flops a point and saves 1.5 KB of
 * stack over storing unit vectors. */
static float build_normal(const mat3f_t *r, float s, const struct points *pts, int n,
                          float *jtj, float *jtr)
{
    memset(jtj, 0, 16 * sizeof(float));
    memset(jtr, 0, 4 * sizeof(float));
    float ss = 0.0f;
    for (int i = 0; i < n; i++) {
        vec3f_t bu = unit(corrected(pts, i));
        vec3f_t gb = mat3f_tmul_vec(r, unit(gravity(pts, i)));   /* R^T g */
        float res = vec3f_dot(gb, bu) - s;
        vec3f_t e = vec3f_cross(bu, gb);                /* d res / d δ */
        float j[4] = {e.x, e.y, e.z, -1.0f};
        for (int a = 0; a < 4; a++) {
            jtr[a] += j[a] * res;
            for (int c = 0; c < 4; c++) {
                jtj[a * 4 + c] += j[a] * j[c];
            }
        }
        ss += res * res;
    }
    return sqrtf(ss / (float)n);
}

/* Marginal information of the three angles (s eliminated), normalised by n·cos²(dip).
 * eig ascending, vec columns the axes. */
static int angle_information(const float *jtj, int n, float cos2, float *vec, float *eig)
{
    float m[9];
    float inv_ss = 1.0f / jtj[15];
    for (int a = 0; a < 3; a++) {
        for (int c = 0; c < 3; c++) {
            m[a * 3 + c] = (jtj[a * 4 + c] - jtj[a * 4 + 3] * jtj[3 * 4 + c] * inv_ss) /
                           ((float)n * cos2);
        }
    }
    return linalg_sym_eigen(m, vec, eig, 3);
}

enum cal_reason cal_rotation_solve(const mat3f_t *w, vec3f_t h, const vec3f_t *m,
                                   const vec3f_t *acc, int n, int max_iter,
                                   struct cal_rotation_result *out)
{
    return cal_rotation_solve_acc_offset(w, h, m, acc, vec3f(0.0f, 0.0f, 0.0f), n, max_iter, out);
}

void cal_rotation_result_reset(struct cal_rotation_result *out)
{
    out->r = mat3f_identity();
    out->sin_dip = NAN;
    out->dip_deg = NAN;
    out->info_min = 0.0f;
    out->info_max = 0.0f;
    out->observed_axes = 0;
    out->residual_rms = NAN;
    out->angle_deg = 0.0f;
}

enum cal_reason cal_rotation_solve_acc_offset(const mat3f_t *w, vec3f_t h, const vec3f_t *m, const vec3f_t *acc,
                                              vec3f_t acc_offset_g, int n, int max_iter,
                                              struct cal_rotation_result *out)
{
    const struct points pts = {w, h, m, acc, acc_offset_g};
    cal_rotation_result_reset(out);
    if (n < 4) {
        return CAL_FAIL_TOO_FEW_POINTS;
    }
    if (max_iter > MAX_ITER) {
        max_iter = MAX_ITER;
    }
    float s = 0.0f;
    for (int i = 0; i < n; i++) {
        vec3f_t bi = corrected(&pts, i);
        float nb = vec3f_is_finite(bi) ? vec3f_norm(bi) : 0.0f;
        vec3f_t gi = gravity(&pts, i);
        float ng = vec3f_is_finite(gi) ? vec3f_norm(gi) : 0.0f;
        if (!(nb > 0.0f) || !(ng > 0.0f) || !isfinite(nb) || !isfinite(ng)) {
            return CAL_FAIL_INVALID_INPUT;
        }
        s += vec3f_dot(bi, gi) / (nb * ng);
    }
    s /= (float)n;   /* start: mean sin(dip) with R = I */
    mat3f_t r = mat3f_identity();
    float jtj[16], jtr[4];
    float cos2 = fmaxf(1.0f - s * s, 1e-4f);
    float vec[9], eig[3];
    for (int it = 0; it < max_iter; it++) {
        build_normal(&r, s, &pts, n, jtj, jtr);
        if (angle_information(jtj, n, cos2, vec, eig) != 0 || !(jtj[15] > 0.0f)) {
            return CAL_FAIL_NUMERICAL;
        }
        /* Step in the observed eigen-directions only (pseudo-inverse of the Schur
         * complement), then s from its own row. Unobserved axes keep their start value. */
        float inv_ss = 1.0f / jtj[15];
        float g3[3];
        for (int a = 0; a < 3; a++) {
            g3[a] = -(jtr[a] - jtj[a * 4 + 3] * jtr[3] * inv_ss) / ((float)n * cos2);
        }
        vec3f_t delta = vec3f(0.0f, 0.0f, 0.0f);
        for (int k = 0; k < 3; k++) {
            if (eig[k] < CAL_ROTATION_MIN_INFO) {
                continue;
            }
            float proj = vec[0 * 3 + k] * g3[0] + vec[1 * 3 + k] * g3[1] + vec[2 * 3 + k] * g3[2];
            float c = proj / eig[k];
            delta = vec3f_add(delta, vec3f(c * vec[0 * 3 + k], c * vec[1 * 3 + k], c * vec[2 * 3 + k]));
        }
        float ds = -(jtr[3] + jtj[3 * 4 + 0] * delta.x + jtj[3 * 4 + 1] * delta.y +
                     jtj[3 * 4 + 2] * delta.z) * inv_ss;
        if (!vec3f_is_finite(delta) || !isfinite(ds)) {
            return CAL_FAIL_NUMERICAL;
        }
        mat3f_t dr = cal_rotation_from_vector(delta);
        r = mat3f_mul(&r, &dr);
        s += ds;
        cos2 = fmaxf(1.0f - s * s, 1e-4f);
        if (vec3f_norm(delta) < 1e-7f && fabsf(ds) < 1e-7f) {
            break;
        }
    }
    out->residual_rms = build_normal(&r, s, &pts, n, jtj, jtr);
    if (angle_information(jtj, n, cos2, vec, eig) != 0) {
        return CAL_FAIL_NUMERICAL;
    }
    int observed = cal_rotation_observed_axes(eig);
    float angle_deg = rotation_angle_deg(&r);
    if (!(angle_deg <= CAL_ROTATION_MAX_DEG) || !(fabsf(s) < 1.0f)) {
        return CAL_FAIL_NUMERICAL;
    }
    out->r = r;
    out->sin_dip = s;
    out->dip_deg = asinf(s) * DEG_PER_RAD;
    out->info_min = eig[0];
    out->info_max = eig[2];
    out->observed_axes = observed;
    out->angle_deg = angle_deg;
    return CAL_OK;
}

int cal_rotation_observed_axes(const float *eig)
{
    int observed = 0;
    for (int k = 0; k < 3; k++) {
        observed += (eig[k] >= CAL_ROTATION_MIN_INFO);
    }
    return observed;
}
