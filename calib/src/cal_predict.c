#include "calib/cal_predict.h"

#include <math.h>
#include <string.h>

#include "calib/linalg.h"
#include "calib/angles.h"
#include "calib/trig.h"

#define MAX_P 9

/* Parameters: p[0..2] hard iron; full model p[3..8] = W xx yy zz xy xz yz; sphere p[3] = the
 * common diagonal of W. */
static void params_of(const struct ellipsoid_solution *sol, int sphere, float *p)
{
    const float (*w)[3] = sol->w.m;
    p[0] = sol->hard_iron_ut.x;
    p[1] = sol->hard_iron_ut.y;
    p[2] = sol->hard_iron_ut.z;
    if (sphere) {
        p[3] = w[0][0];
    } else {
        p[3] = w[0][0];
        p[4] = w[1][1];
        p[5] = w[2][2];
        p[6] = w[0][1];
        p[7] = w[0][2];
        p[8] = w[1][2];
    }
}

static void model_of(const float *p, int sphere, vec3f_t *h, mat3f_t *w)
{
    *h = vec3f(p[0], p[1], p[2]);
    if (sphere) {
        mat3f_t s = {{{p[3], 0.0f, 0.0f}, {0.0f, p[3], 0.0f}, {0.0f, 0.0f, p[3]}}};
        *w = s;
    } else {
        mat3f_t s = {{{p[3], p[6], p[7]}, {p[6], p[4], p[8]}, {p[7], p[8], p[5]}}};
        *w = s;
    }
}

/* d r / d p of r = |W(m − h)| at one point. */
static void residual_gradient(const float *p, int sphere, vec3f_t m, float *g)
{
    vec3f_t h;
    mat3f_t w;
    model_of(p, sphere, &h, &w);
    vec3f_t d = vec3f_sub(m, h);
    vec3f_t c = mat3f_mul_vec(&w, d);
    float len = vec3f_norm(c);
    vec3f_t u = (len > 0.0f) ? vec3f_scale(c, 1.0f / len) : vec3f(0.0f, 0.0f, 0.0f);
    vec3f_t dh = vec3f_scale(mat3f_tmul_vec(&w, u), -1.0f);
    g[0] = dh.x;
    g[1] = dh.y;
    g[2] = dh.z;
    if (sphere) {
        g[3] = vec3f_dot(u, d);
    } else {
        g[3] = u.x * d.x;
        g[4] = u.y * d.y;
        g[5] = u.z * d.z;
        g[6] = u.x * d.y + u.y * d.x;
        g[7] = u.x * d.z + u.z * d.x;
        g[8] = u.y * d.z + u.z * d.y;
    }
}

/* d c / d p of the corrected field c = W(m − h) at one reading (columns: parameters). */
static void corrected_gradient(const float *p, int sphere, vec3f_t m, vec3f_t *dc)
{
    vec3f_t h;
    mat3f_t w;
    model_of(p, sphere, &h, &w);
    vec3f_t d = vec3f_sub(m, h);
    for (int k = 0; k < 3; k++) {
        dc[k] = vec3f(-w.m[0][k], -w.m[1][k], -w.m[2][k]);   /* −W e_k */
    }
    if (sphere) {
        dc[3] = d;
    } else {
        dc[3] = vec3f(d.x, 0.0f, 0.0f);
        dc[4] = vec3f(0.0f, d.y, 0.0f);
        dc[5] = vec3f(0.0f, 0.0f, d.z);
        dc[6] = vec3f(d.y, d.x, 0.0f);
        dc[7] = vec3f(d.z, 0.0f, d.x);
        dc[8] = vec3f(0.0f, d.z, d.y);
    }
}

/* Body frame = (Rz(ψ)·Ry(θ)·Rx(φ))ᵀ·NED: the explicit Ryᵀ then Rxᵀ of a level-frame
 * vector (after Rzᵀ), shared by the test field and the heading gradient. */
static vec3f_t level_to_body(vec3f_t n1, float cp, float sp, float cr, float sr)
{
    vec3f_t n2 = vec3f(cp * n1.x - sp * n1.z, n1.y, sp * n1.x + cp * n1.z); /* Ryᵀ */
    return vec3f(n2.x, cr * n2.y + sr * n2.z, -sr * n2.y + cr * n2.z);      /* Rxᵀ */
}

/* Normal matrix JᵀJ of the geometric fit over the points. */
static void normal_of_points(const float *p, int sphere_model, const vec3f_t *m_ut, int n, float *jtj)
{
    const int np = sphere_model ? 4 : 9;
    memset(jtj, 0, sizeof(float) * MAX_P * MAX_P);
    for (int i = 0; i < n; i++) {
        float g[MAX_P];
        residual_gradient(p, sphere_model, m_ut[i], g);
        for (int a = 0; a < np; a++) {
            for (int b = 0; b < np; b++) {
                jtj[a * np + b] += g[a] * g[b];
            }
        }
    }
}

/* One-sided 99 % point of χ²(k)/k (Wilson-Hilferty; within 1 % of the table for k ≥ 2). */
static float chi2_99_per_dof(int k)
{
    const float z99 = 2.3263f;
    float v = 2.0f / (9.0f * (float)k);
    float c = 1.0f - v + z99 * sqrtf(v);
    return c * c * c;
}

float cal_predict_noise_ut(float residual_rms_ut, int n, int np, float point_noise_ut)
{
    if (!(point_noise_ut > 0.0f) || !isfinite(point_noise_ut) || n <= np) {
        return residual_rms_ut;
    }
    const int dof = n - np;
    const float to_sigma2 = (float)n / (float)dof;          /* the predictor's correction */
    const float s2 = residual_rms_ut * residual_rms_ut * to_sigma2;
    const float p2 = point_noise_ut * point_noise_ut;
    /* Misfit: only what the residual shows beyond what noise alone reaches at 99 %. */
    const float misfit2 = fmaxf(s2 - chi2_99_per_dof(dof) * p2, 0.0f);
    return sqrtf((p2 + misfit2) / to_sigma2);
}

int cal_predict_space_begin_from_normal(struct cal_predict_state *st, const struct ellipsoid_solution *sol,
                                        const float *jtj, int n, float residual_rms_ut, float dip_deg,
                                        int sphere_model)
{
    const int np = sphere_model ? 4 : 9;
    st->np = np;
    st->sphere = sphere_model;
    st->index = 0;
    st->var_sum = 0.0f;
    st->count = 0;
    if (n <= np || !isfinite(residual_rms_ut) || !isfinite(dip_deg)) {
        return -1;
    }
    params_of(sol, sphere_model, st->p);
    /* The covariance shape (JᵀJ)⁻¹ once, column by column (np Cholesky solves). */
    float *cov = st->cov;
    for (int c = 0; c < np; c++) {
        float a_copy[MAX_P * MAX_P], x[MAX_P];
        memcpy(a_copy, jtj, sizeof(float) * (size_t)(np * np));
        memset(x, 0, sizeof x);
        x[c] = 1.0f;
        if (linalg_cholesky_solve(a_copy, x, np) != 0) {
            return -1;
        }
        for (int r = 0; r < np; r++) {
            cov[r * np + c] = x[r];
        }
    }
    /* Noise from the residual, corrected for the degrees of freedom the fit absorbed. */
    st->sigma2 = residual_rms_ut * residual_rms_ut * (float)n / (float)(n - np);

    /* Test attitudes: the world field from the solution's own field and dip; each reading
     * is what the solved distortion would give, m = W⁻¹·b + h. */
    if (!mat3f_inverse(&sol->w, &st->winv, 1e-6f)) {
        return -1;
    }
    st->hard_iron_ut = sol->hard_iron_ut;
    st->f = sol->field_ut;
    st->cd = trig_cosf(dip_deg * RAD_PER_DEG);
    st->sd = trig_sinf(dip_deg * RAD_PER_DEG);
    if (!(st->f * st->cd > 0.0f)) {
        return -1; /* no horizontal field: heading undefined */
    }
    return 0;
}

int cal_predict_space_begin(struct cal_predict_state *st, const struct ellipsoid_solution *sol, const vec3f_t *m_ut,
                            int n, float residual_rms_ut, float dip_deg, int sphere_model)
{
    float p[MAX_P], jtj[MAX_P * MAX_P];
    params_of(sol, sphere_model, p);
    normal_of_points(p, sphere_model, m_ut, n > 0 ? n : 0, jtj);
    return cal_predict_space_begin_from_normal(st, sol, jtj, n, residual_rms_ut, dip_deg, sphere_model);
}

#define PREDICT_TILTS 3
#define PREDICT_HEADINGS 12

int cal_predict_space_iterate(struct cal_predict_state *st, int max_attitudes)
{
    static const float tilts[PREDICT_TILTS][2] = {{0.0f, 0.0f}, {60.0f, 0.0f}, {0.0f, 60.0f}};
    const int np = st->np, sphere_model = st->sphere;
    const float *p = st->p, *cov = st->cov;
    const float f = st->f, cd = st->cd, sd = st->sd;
    for (int done = 0; done < max_attitudes && st->index < PREDICT_TILTS * PREDICT_HEADINGS; done++, st->index++) {
        const int t = st->index / PREDICT_HEADINGS, k = st->index % PREDICT_HEADINGS;
        float cp = trig_cosf(tilts[t][0] * RAD_PER_DEG), sp = trig_sinf(tilts[t][0] * RAD_PER_DEG);
        float cr = trig_cosf(tilts[t][1] * RAD_PER_DEG), sr = trig_sinf(tilts[t][1] * RAD_PER_DEG);
        float psi = (float)k * 30.0f * RAD_PER_DEG, cy = trig_cosf(psi), sy = trig_sinf(psi);
        /* Body = (Rz(ψ)·Ry(θ)·Rx(φ))ᵀ·NED for the field (f cd, 0, f sd). */
        vec3f_t n1 = vec3f(cy * f * cd, -sy * f * cd, f * sd); /* Rzᵀ */
        vec3f_t b = level_to_body(n1, cp, sp, cr, sr);
        vec3f_t m = vec3f_add(mat3f_mul_vec(&st->winv, b), st->hard_iron_ut);
        /* Heading gradient, analytic: in the level frame the field is (H cos ψ, −H sin ψ,
         * Z) and ψ = atan2(−y, x), so d ψ/d h = −(sin ψ, cos ψ, 0)/H; in the body frame
         * the same rotation as the field. Times d c/d p (analytic). */
        vec3f_t dc[MAX_P];
        corrected_gradient(p, sphere_model, m, dc);
        const float k_deg = DEG_PER_RAD / (f * cd);
        vec3f_t dpsi = level_to_body(vec3f(-sy * k_deg, -cy * k_deg, 0.0f), cp, sp, cr, sr);
        float grad[MAX_P] = {0}; /* only np entries are set; the copy below reads all */
        for (int a = 0; a < np; a++) {
            grad[a] = vec3f_dot(dpsi, dc[a]);
        }
        float quad = 0.0f;
        for (int a = 0; a < np; a++) {
            float row = 0.0f;
            for (int c = 0; c < np; c++) {
                row += cov[a * np + c] * grad[c];
            }
            quad += grad[a] * row;
        }
        st->var_sum += st->sigma2 * quad;
        st->count++;
    }
    return st->index < PREDICT_TILTS * PREDICT_HEADINGS;
}

float cal_predict_space_finish(const struct cal_predict_state *st)
{
    return sqrtf(st->var_sum / (float)st->count);
}

static float run_to_end(struct cal_predict_state *st, int began)
{
    if (began != 0) {
        return NAN;
    }
    while (cal_predict_space_iterate(st, PREDICT_TILTS * PREDICT_HEADINGS)) {
    }
    return cal_predict_space_finish(st);
}

float cal_predict_space_heading_error_deg(const struct ellipsoid_solution *sol, const vec3f_t *m_ut, int n,
                                          float residual_rms_ut, float dip_deg, int sphere_model)
{
    struct cal_predict_state st;
    return run_to_end(&st, cal_predict_space_begin(&st, sol, m_ut, n, residual_rms_ut, dip_deg, sphere_model));
}

float cal_predict_space_heading_error_from_normal_deg(const struct ellipsoid_solution *sol, const float *jtj, int n,
                                                      float residual_rms_ut, float dip_deg, int sphere_model)
{
    struct cal_predict_state st;
    return run_to_end(&st, cal_predict_space_begin_from_normal(&st, sol, jtj, n, residual_rms_ut, dip_deg, sphere_model));
}
