/* Geometric refinement of the ellipsoid fit: Levenberg-Marquardt on |W(m − h)| − M. */
#include "calib/ellipsoid_fit.h"
#include "calib/linalg.h"

#include <math.h>
#include <string.h>

#define NP 9            /* h (3), symmetric W (6: 00 11 22 01 02 12) */
#define MAX_ITER 20

static mat3f_t w_from_params(const float *p)
{
    mat3f_t w = {{{p[3], p[6], p[7]}, {p[6], p[4], p[8]}, {p[7], p[8], p[5]}}};
    return w;
}

/* Residuals are in units of M and h in units of M, so every Jacobian column is O(1)
 * and the float32 normal matrix stays well scaled. */
static float cost_of(const float *p, const vec3f_t *m, int n, float inv_field)
{
    mat3f_t w = w_from_params(p);
    vec3f_t h = vec3f(p[0], p[1], p[2]);
    float c = 0.0f;
    for (int i = 0; i < n; i++) {
        vec3f_t y = mat3f_mul_vec(&w, vec3f_sub(vec3f_scale(m[i], inv_field), h));
        float r = vec3f_norm(y) - 1.0f;
        c += r * r;
    }
    return c;
}

enum cal_reason ellipsoid_fit_refine_begin(struct ellipsoid_refine_state *st, const struct ellipsoid_solution *sol,
                                           const vec3f_t *m_ut, int n, int max_iter)
{
    if (n < ELLIPSOID_TERMS) {
        return CAL_FAIL_TOO_FEW_POINTS;
    }
    for (int i = 0; i < n; i++) {
        if (!vec3f_is_finite(m_ut[i])) {
            return CAL_FAIL_INVALID_INPUT;
        }
    }
    if (!(sol->field_ut > 0.0f)) {
        return CAL_FAIL_INVALID_INPUT;
    }
    if (max_iter > MAX_ITER) {
        max_iter = MAX_ITER;
    }
    st->max_iter = max_iter;
    st->it = 0;
    st->field_ut = sol->field_ut;
    st->inv_field = 1.0f / sol->field_ut;
    const float inv_field = st->inv_field;
    /* Scaled parameters: h/M, and W/M·M = W (maps m/M to unit length). */
    float *p = st->p;
    p[0] = sol->hard_iron_ut.x * inv_field;
    p[1] = sol->hard_iron_ut.y * inv_field;
    p[2] = sol->hard_iron_ut.z * inv_field;
    p[3] = sol->w.m[0][0];
    p[4] = sol->w.m[1][1];
    p[5] = sol->w.m[2][2];
    p[6] = 0.5f * (sol->w.m[0][1] + sol->w.m[1][0]);
    p[7] = 0.5f * (sol->w.m[0][2] + sol->w.m[2][0]);
    p[8] = 0.5f * (sol->w.m[1][2] + sol->w.m[2][1]);
    st->cost = cost_of(p, m_ut, n, inv_field);
    if (!isfinite(st->cost)) {
        return CAL_FAIL_NUMERICAL;
    }
    st->lambda = 1e-3f;
    return CAL_OK;
}

int ellipsoid_fit_refine_iterate(struct ellipsoid_refine_state *st, const vec3f_t *m_ut, int n)
{
    if (st->it >= st->max_iter) {
        return 0;
    }
    float *p = st->p;
    const float inv_field = st->inv_field;
    {
        float jtj[NP * NP], jtr[NP];
        memset(jtj, 0, sizeof(jtj));
        memset(jtr, 0, sizeof(jtr));
        mat3f_t w = w_from_params(p);
        vec3f_t h = vec3f(p[0], p[1], p[2]);
        for (int i = 0; i < n; i++) {
            vec3f_t d = vec3f_sub(vec3f_scale(m_ut[i], inv_field), h);
            vec3f_t y = mat3f_mul_vec(&w, d);
            float rho = vec3f_norm(y);
            if (!(rho > 1e-6f)) {
                continue;   /* a point at the centre carries no direction information */
            }
            float inv_rho = 1.0f / rho;
            vec3f_t wy = mat3f_mul_vec(&w, y);   /* W symmetric: d rho/d h = −W y / rho */
            float j[NP] = {
                -wy.x * inv_rho, -wy.y * inv_rho, -wy.z * inv_rho,
                y.x * d.x * inv_rho, y.y * d.y * inv_rho, y.z * d.z * inv_rho,
                (y.x * d.y + y.y * d.x) * inv_rho, (y.x * d.z + y.z * d.x) * inv_rho,
                (y.y * d.z + y.z * d.y) * inv_rho,
            };
            float r = rho - 1.0f;
            for (int a = 0; a < NP; a++) {
                jtr[a] += j[a] * r;
                for (int b = a; b < NP; b++) {
                    jtj[a * NP + b] += j[a] * j[b];
                }
            }
        }
        for (int a = 0; a < NP; a++) {
            for (int b = 0; b < a; b++) {
                jtj[a * NP + b] = jtj[b * NP + a];
            }
        }
        int improved = 0;
        /* Marquardt: raise lambda until a step lowers the cost (bounded tries). */
        for (int tries = 0; tries < 6 && !improved; tries++) {
            float lhs[NP * NP], step[NP];
            memcpy(lhs, jtj, sizeof(lhs));
            for (int a = 0; a < NP; a++) {
                lhs[a * NP + a] *= 1.0f + st->lambda;
                lhs[a * NP + a] += 1e-12f;
                step[a] = -jtr[a];
            }
            if (linalg_cholesky_solve(lhs, step, NP) != 0) {
                st->lambda *= 10.0f;
                continue;
            }
            float trial[NP];
            for (int a = 0; a < NP; a++) {
                trial[a] = p[a] + step[a];
            }
            float c = cost_of(trial, m_ut, n, inv_field);
            if (isfinite(c) && c < st->cost) {
                float gain = st->cost - c;
                memcpy(p, trial, sizeof(trial));
                improved = 1;
                st->lambda = fmaxf(st->lambda * 0.1f, 1e-7f);
                if (gain <= 1e-6f * st->cost) {
                    st->it = st->max_iter;   /* converged to float resolution */
                }
                st->cost = c;
            } else {
                st->lambda *= 10.0f;
            }
        }
        if (!improved) {
            st->it = st->max_iter;   /* no step lowers the cost: stop */
            return 0;
        }
    }
    st->it++;
    return st->it < st->max_iter;
}

enum cal_reason ellipsoid_fit_refine_finish(const struct ellipsoid_refine_state *st, struct ellipsoid_solution *sol)
{
    const float *p = st->p;
    mat3f_t w = w_from_params(p);
    float emin, emax;
    /* Positive definiteness must survive the refinement; fall back otherwise. */
    if (ellipsoid_w_eig_range(&w, &emin, &emax) != 0) {
        return CAL_FAIL_NUMERICAL;
    }
    sol->w = w;
    sol->hard_iron_ut = vec3f(p[0] * st->field_ut, p[1] * st->field_ut, p[2] * st->field_ut);
    sol->axis_ratio = emax / emin;
    return CAL_OK;
}

enum cal_reason ellipsoid_fit_refine(struct ellipsoid_solution *sol, const vec3f_t *m_ut, int n,
                                     int max_iter)
{
    struct ellipsoid_refine_state st;
    enum cal_reason r = ellipsoid_fit_refine_begin(&st, sol, m_ut, n, max_iter);
    if (r != CAL_OK) {
        return r;
    }
    while (ellipsoid_fit_refine_iterate(&st, m_ut, n)) {
    }
    return ellipsoid_fit_refine_finish(&st, sol);
}

float ellipsoid_residual_rms_ut(const struct ellipsoid_solution *sol, const vec3f_t *m_ut, int n)
{
    if (n <= 0) {
        return NAN;
    }
    float s = 0.0f;
    for (int i = 0; i < n; i++) {
        vec3f_t y = mat3f_mul_vec(&sol->w, vec3f_sub(m_ut[i], sol->hard_iron_ut));
        float r = vec3f_norm(y) - sol->field_ut;
        s += r * r;
    }
    return sqrtf(s / (float)n);
}
