/* The ellipsoid fit's residuals, normal matrix and refinement from its moments. */
#include "calib/ellipsoid_moments.h"
#include "calib/linalg.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define NT ELLIPSOID_TERMS
#define MAX_P ELLIPSOID_MOMENTS_MAX_P
#define MAX_ITER 20

/* Scaled parameters x: h/M (3), then W (6, or the scale k for the sphere). */
static int n_params(int sphere) { return sphere ? 4 : 9; }

static mat3f_t w_of(const float *x, int sphere)
{
    if (sphere) {
        mat3f_t s = {{{x[3], 0.0f, 0.0f}, {0.0f, x[3], 0.0f}, {0.0f, 0.0f, x[3]}}};
        return s;
    }
    mat3f_t w = {{{x[3], x[6], x[7]}, {x[6], x[4], x[8]}, {x[7], x[8], x[5]}}};
    return w;
}

/* q of a quadratic form qf (= WᵀW) and offset e = (c0 − h)/M; st = s/M. */
static void form_of(const mat3f_t *qf, vec3f_t e, float st, float *q)
{
    const float (*a)[3] = qf->m;
    q[0] = st * st * a[0][0];
    q[1] = st * st * a[1][1];
    q[2] = st * st * a[2][2];
    q[3] = st * st * a[0][1];
    q[4] = st * st * a[0][2];
    q[5] = st * st * a[1][2];
    vec3f_t qe = mat3f_mul_vec(qf, e);
    q[6] = st * qe.x;
    q[7] = st * qe.y;
    q[8] = st * qe.z;
    q[9] = vec3f_dot(e, qe);
}

struct frame {
    float inv_field; /* 1/M */
    float st;        /* s/M */
    vec3f_t c0;      /* accumulator centre / M */
};

static struct frame frame_of(const struct ellipsoid_acc *acc, float field_ut)
{
    struct frame f;
    f.inv_field = 1.0f / field_ut;
    f.st = acc->scale_ut * f.inv_field;
    f.c0 = vec3f_scale(acc->centre_ut, f.inv_field);
    return f;
}

/* q(x) and, when dq is given, its derivatives dq[a*NT + t] (column a = parameter a). */
static void form_and_jacobian(const struct frame *f, const float *x, int sphere, float *q, float *dq)
{
    mat3f_t w = w_of(x, sphere);
    mat3f_t qf = mat3f_mul(&w, &w);
    vec3f_t e = vec3f_sub(f->c0, vec3f(x[0], x[1], x[2]));
    form_of(&qf, e, f->st, q);
    if (!dq) {
        return;
    }
    const int np = n_params(sphere);
    vec3f_t qe = mat3f_mul_vec(&qf, e);
    const float qev[3] = {qe.x, qe.y, qe.z};
    for (int k = 0; k < 3; k++) { /* h: Q fixed, e moves by −e_k */
        const size_t off = (size_t)k * NT;
        float *d = dq + off;
        memset(d, 0, NT * sizeof(float));
        d[6] = -f->st * qf.m[0][k];
        d[7] = -f->st * qf.m[1][k];
        d[8] = -f->st * qf.m[2][k];
        d[9] = -2.0f * qev[k];
    }
    for (int a = 3; a < np; a++) { /* W: dQ = E·W + W·E */
        mat3f_t ed = {{{0}}};
        if (sphere) {
            ed = mat3f_identity();
        } else {
            static const int ij[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
            int i = ij[a - 3][0], j = ij[a - 3][1];
            ed.m[i][j] = 1.0f;
            ed.m[j][i] = 1.0f;
        }
        mat3f_t ew = mat3f_mul(&ed, &w), we = mat3f_mul(&w, &ed), dqf;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                dqf.m[i][j] = ew.m[i][j] + we.m[i][j];
            }
        }
        form_of(&dqf, e, f->st, dq + (size_t)a * NT);
    }
}

/* ‖R·(q − e₁₀)‖² and the residual vector. */
static float cost_of(const struct ellipsoid_acc *acc, const float *q, float *res)
{
    float d[NT];
    memcpy(d, q, sizeof d);
    d[9] -= 1.0f;
    linalg_tri_mul(acc->r, NT, d, res);
    float c = 0.0f;
    for (int i = 0; i < NT; i++) {
        c += res[i] * res[i];
    }
    return c;
}

static void params_of(const struct ellipsoid_solution *sol, int sphere, float inv_field, float *x)
{
    x[0] = sol->hard_iron_ut.x * inv_field;
    x[1] = sol->hard_iron_ut.y * inv_field;
    x[2] = sol->hard_iron_ut.z * inv_field;
    const float (*w)[3] = sol->w.m;
    if (sphere) {
        x[3] = (w[0][0] + w[1][1] + w[2][2]) / 3.0f;
    } else {
        x[3] = w[0][0], x[4] = w[1][1], x[5] = w[2][2];
        x[6] = 0.5f * (w[0][1] + w[1][0]), x[7] = 0.5f * (w[0][2] + w[2][0]), x[8] = 0.5f * (w[1][2] + w[2][1]);
    }
}

static int usable(const struct ellipsoid_acc *acc, const struct ellipsoid_solution *sol)
{
    return acc->count > 0 && sol->field_ut > 0.0f && isfinite(sol->field_ut) && vec3f_is_finite(sol->hard_iron_ut);
}

float ellipsoid_moments_residual_rms_ut(const struct ellipsoid_acc *acc, const struct ellipsoid_solution *sol)
{
    if (!usable(acc, sol)) {
        return NAN;
    }
    struct frame f = frame_of(acc, sol->field_ut);
    float x[MAX_P], q[NT], res[NT];
    params_of(sol, 0, f.inv_field, x);
    form_and_jacobian(&f, x, 0, q, NULL);
    /* r = M(ρ − 1) ≈ (M/2)(ρ² − 1) */
    return 0.5f * sol->field_ut * sqrtf(cost_of(acc, q, res) / (float)acc->count);
}

/* JᵀJ of the scaled problem: columns R·dq_a. */
static void scaled_normal(const struct ellipsoid_acc *acc, const float *dq, int np, float *jtj, float *cols)
{
    for (int a = 0; a < np; a++) {
        linalg_tri_mul(acc->r, NT, dq + (size_t)a * NT, cols + (size_t)a * NT);
    }
    for (int a = 0; a < np; a++) {
        for (int b = a; b < np; b++) {
            float s = 0.0f;
            for (int t = 0; t < NT; t++) {
                s += cols[a * NT + t] * cols[b * NT + t];
            }
            jtj[a * np + b] = s;
            jtj[b * np + a] = s;
        }
    }
}

int ellipsoid_moments_normal(const struct ellipsoid_acc *acc, const struct ellipsoid_solution *sol, int sphere,
                             float *jtj)
{
    if (!usable(acc, sol)) {
        return -1;
    }
    const int np = n_params(sphere);
    struct frame f = frame_of(acc, sol->field_ut);
    float x[MAX_P], q[NT], dq[MAX_P * NT], cols[MAX_P * NT];
    params_of(sol, sphere, f.inv_field, x);
    form_and_jacobian(&f, x, sphere, q, dq);
    scaled_normal(acc, dq, np, jtj, cols);
    /* r (µT) = (M/2)(ρ² − 1): d r/d x = (M/2)·R·dq; and h = M·x[0..2], so d/d h = (1/M) d/d x. */
    for (int a = 0; a < np; a++) {
        float sa = (a < 3) ? 0.5f : 0.5f * sol->field_ut;
        for (int b = 0; b < np; b++) {
            float sb = (b < 3) ? 0.5f : 0.5f * sol->field_ut;
            jtj[a * np + b] *= sa * sb;
        }
    }
    for (int a = 0; a < np * np; a++) {
        if (!isfinite(jtj[a])) {
            return -1;
        }
    }
    return 0;
}

enum cal_reason ellipsoid_moments_refine(const struct ellipsoid_acc *acc, struct ellipsoid_solution *sol, int sphere,
                                         int max_iter)
{
    if (!usable(acc, sol)) {
        return CAL_FAIL_INVALID_INPUT;
    }
    if (max_iter > MAX_ITER) {
        max_iter = MAX_ITER;
    }
    const int np = n_params(sphere);
    struct frame f = frame_of(acc, sol->field_ut);
    float x[MAX_P], q[NT], res[NT], dq[MAX_P * NT], cols[MAX_P * NT], jtj[MAX_P * MAX_P];
    params_of(sol, sphere, f.inv_field, x);
    form_and_jacobian(&f, x, sphere, q, dq);
    float cost = cost_of(acc, q, res);
    if (!isfinite(cost)) {
        return CAL_FAIL_NUMERICAL;
    }
    float lambda = 1e-3f;
    for (int it = 0; it < max_iter; it++) {
        scaled_normal(acc, dq, np, jtj, cols);
        float jtr[MAX_P];
        for (int a = 0; a < np; a++) {
            float s = 0.0f;
            for (int t = 0; t < NT; t++) {
                s += cols[a * NT + t] * res[t];
            }
            jtr[a] = s;
        }
        int improved = 0;
        for (int tries = 0; tries < 6 && !improved; tries++) {
            float lhs[MAX_P * MAX_P], step[MAX_P], trial[MAX_P];
            memcpy(lhs, jtj, sizeof lhs);
            for (int a = 0; a < np; a++) {
                lhs[a * np + a] *= 1.0f + lambda;
                lhs[a * np + a] += 1e-12f;
                step[a] = -jtr[a];
            }
            if (linalg_cholesky_solve(lhs, step, np) != 0) {
                lambda *= 10.0f;
                continue;
            }
            for (int a = 0; a < np; a++) {
                trial[a] = x[a] + step[a];
            }
            float tq[NT], tres[NT];
            form_and_jacobian(&f, trial, sphere, tq, NULL);
            float c = cost_of(acc, tq, tres);
            if (isfinite(c) && c < cost) {
                float gain = cost - c;
                memcpy(x, trial, sizeof(float) * (size_t)np);
                cost = c;
                improved = 1;
                lambda = fmaxf(lambda * 0.1f, 1e-7f);
                if (gain <= 1e-6f * cost) {
                    it = max_iter; /* converged to float resolution */
                }
            } else {
                lambda *= 10.0f;
            }
        }
        if (!improved) {
            break;
        }
        form_and_jacobian(&f, x, sphere, q, dq);
        (void)cost_of(acc, q, res);
    }
    mat3f_t w = w_of(x, sphere);
    float emin, emax;
    if (ellipsoid_w_eig_range(&w, &emin, &emax) != 0) {
        return CAL_FAIL_NUMERICAL;
    }
    sol->w = w;
    sol->hard_iron_ut = vec3f(x[0] * sol->field_ut, x[1] * sol->field_ut, x[2] * sol->field_ut);
    sol->axis_ratio = emax / emin;
    if (sphere) {
        sol->natural_field_ut = sol->field_ut / x[3];
    }
    return CAL_OK;
}
