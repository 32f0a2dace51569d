/* One sensor of the factory solve: ellipsoid start, lower-triangular form, LM with drift. */
#include "factory_solve_internal.h"

#include <math.h>
#include <string.h>

#include "calib/ellipsoid_fit.h"
#include "calib/linalg.h"

/* Unknowns: L (6: 00 10 11 20 21 22), h (3), offset drift e (3), gain drift γ (3). */
#define NP_MAX 15
/* A parameter is not determined when its column is this close to a combination of the
 * others (Cholesky pivot of the correlation matrix, 1 − R²). */
#define MIN_PIVOT 1e-5f

int factory_lower_from_gram(const mat3f_t *s, mat3f_t *l)
{
    /* LᵀL = S with L = [[a,0,0],[b,c,0],[d,e,f]]: solve from the last row/column up. */
    float s22 = s->m[2][2];
    if (!(s22 > 0.0f)) {
        return -1;
    }
    float f = sqrtf(s22);
    float e = s->m[1][2] / f, d = s->m[0][2] / f;
    float c2 = s->m[1][1] - e * e;
    if (!(c2 > 0.0f)) {
        return -1;
    }
    float c = sqrtf(c2);
    float b = (s->m[0][1] - d * e) / c;
    float a2 = s->m[0][0] - b * b - d * d;
    if (!(a2 > 0.0f)) {
        return -1;
    }
    mat3f_t out = {{{sqrtf(a2), 0.0f, 0.0f}, {b, c, 0.0f}, {d, e, f}}};
    *l = out;
    return 0;
}

int factory_decompose_lower(const mat3f_t *l, vec3f_t *gain, vec3f_t *nonorth_rad)
{
    /* Columns of T are unit vectors: column j of L is k_j times column j of T. */
    float kx = sqrtf(l->m[0][0] * l->m[0][0] + l->m[1][0] * l->m[1][0] + l->m[2][0] * l->m[2][0]);
    float ky = sqrtf(l->m[1][1] * l->m[1][1] + l->m[2][1] * l->m[2][1]);
    float kz = l->m[2][2];
    if (!(kx > 0.0f) || !(ky > 0.0f) || !(kz > 0.0f) || !(l->m[0][0] > 0.0f) || !(l->m[1][1] > 0.0f) ||
        l->m[0][1] != 0.0f || l->m[0][2] != 0.0f || l->m[1][2] != 0.0f) {
        return -1;
    }
    *gain = vec3f(kx, ky, kz);
    *nonorth_rad = vec3f(asinf(fmaxf(-1.0f, fminf(1.0f, l->m[2][0] / kx))), atan2f(l->m[2][1], l->m[1][1]),
                         atan2f(l->m[1][0], l->m[0][0]));
    return 0;
}

#define fit_problem factory_fit_problem   /* factory_solve.h */

static mat3f_t l_of(const float *x)
{
    mat3f_t l = {{{x[0], 0.0f, 0.0f}, {x[1], x[2], 0.0f}, {x[3], x[4], x[5]}}};
    return l;
}

/* d = (1 + γτ) ⊙ u − h − e·τ */
static vec3f_t centred(const struct fit_problem *p, const float *x, int i)
{
    vec3f_t u = p->u[i];
    float t = p->tau[i];
    if (p->drift_gain) {
        const float *g = &x[9 + 3 * p->drift_offset];
        u = vec3f(u.x * (1.0f + g[0] * t), u.y * (1.0f + g[1] * t), u.z * (1.0f + g[2] * t));
    }
    vec3f_t d = vec3f_sub(u, vec3f(x[6], x[7], x[8]));
    if (p->drift_offset) {
        d = vec3f_sub(d, vec3f_scale(vec3f(x[9], x[10], x[11]), t));
    }
    return d;
}

static float cost_of(const struct fit_problem *p, const float *x)
{
    mat3f_t l = l_of(x);
    float c = 0.0f;
    for (int i = 0; i < p->n; i++) {
        float r = vec3f_norm(mat3f_mul_vec(&l, centred(p, x, i))) - 1.0f;
        c += r * r;
    }
    return c;
}

/* Normal equations JᵀJ, Jᵀr at x. */
static void normal_equations(const struct fit_problem *p, const float *x, float *jtj, float *jtr)
{
    const int np = p->np;
    memset(jtj, 0, sizeof(float) * (size_t)(np * np));
    memset(jtr, 0, sizeof(float) * (size_t)np);
    mat3f_t l = l_of(x);
    for (int i = 0; i < p->n; i++) {
        vec3f_t d = centred(p, x, i);
        vec3f_t c = mat3f_mul_vec(&l, d);
        float rho = vec3f_norm(c);
        if (!(rho > 1e-6f)) {
            continue;
        }
        vec3f_t ch = vec3f_scale(c, 1.0f / rho);
        vec3f_t ltc = mat3f_tmul_vec(&l, ch);   /* Lᵀ ĉ: d r / d d */
        float t = p->tau[i];
        float j[NP_MAX];
        j[0] = ch.x * d.x;
        j[1] = ch.y * d.x;
        j[2] = ch.y * d.y;
        j[3] = ch.z * d.x;
        j[4] = ch.z * d.y;
        j[5] = ch.z * d.z;
        j[6] = -ltc.x;
        j[7] = -ltc.y;
        j[8] = -ltc.z;
        int k = 9;
        if (p->drift_offset) {
            j[k++] = -t * ltc.x;
            j[k++] = -t * ltc.y;
            j[k++] = -t * ltc.z;
        }
        if (p->drift_gain) {
            j[k++] = t * p->u[i].x * ltc.x;
            j[k++] = t * p->u[i].y * ltc.y;
            j[k++] = t * p->u[i].z * ltc.z;
        }
        float r = rho - 1.0f;
        for (int a = 0; a < np; a++) {
            jtr[a] += j[a] * r;
            for (int b = 0; b < np; b++) {
                jtj[a * np + b] += j[a] * j[b];
            }
        }
    }
}

/* Smallest Cholesky pivot of the correlation matrix of J (1 for orthogonal columns, 0 for
 * a dependent one). */
static float min_pivot(float *c, int np)
{
    /* In place: c holds JᵀJ and is turned into its correlation matrix, then factored. */
    float d0[NP_MAX];
    for (int a = 0; a < np; a++) {
        d0[a] = sqrtf(c[a * np + a]);
    }
    for (int a = 0; a < np; a++) {
        for (int b = 0; b < np; b++) {
            float den = d0[a] * d0[b];
            c[a * np + b] = (den > 0.0f) ? c[a * np + b] / den : 0.0f;
        }
    }
    float worst = 1.0f;
    for (int j = 0; j < np; j++) {
        float d = c[j * np + j];
        for (int k = 0; k < j; k++) {
            d -= c[j * np + k] * c[j * np + k];
        }
        if (!(d > 0.0f)) {
            return 0.0f;
        }
        worst = fminf(worst, d);
        float ljj = sqrtf(d);
        c[j * np + j] = ljj;
        for (int i = j + 1; i < np; i++) {
            float s = c[i * np + j];
            for (int k = 0; k < j; k++) {
                s -= c[i * np + k] * c[j * np + k];
            }
            c[i * np + j] = s / ljj;
        }
    }
    return worst;
}

static enum factory_reason from_cal_reason(enum cal_reason r)
{
    switch (r) {
    case CAL_OK: return FACTORY_OK;
    case CAL_FAIL_TOO_FEW_POINTS: return FACTORY_FAIL_TOO_FEW_POSITIONS;
    case CAL_FAIL_COPLANAR: return FACTORY_FAIL_COPLANAR;
    case CAL_FAIL_POOR_COVERAGE:
    case CAL_FAIL_NOT_ELLIPSOID: return FACTORY_FAIL_POOR_COVERAGE;
    case CAL_FAIL_SOFT_IRON_IMPLAUSIBLE: return FACTORY_FAIL_PARAMS_IMPLAUSIBLE;
    case CAL_FAIL_INVALID_INPUT: return FACTORY_FAIL_INVALID_INPUT;
    default: return FACTORY_FAIL_NUMERICAL;
    }
}

/* One damping try of a Levenberg-Marquardt iteration (the resumable form:
 * factory_fit_sensor_iterate; an iteration is up to 8 tries, each one normal-equation build
 * and solve). noinline (here and below): the LM's and the ellipsoid start's frames are then
 * never on the stack together (stack budget, docs/benchmarks.md). Returns 1 while more
 * tries or iterations are due. */
__attribute__((noinline)) static int lm_try(struct factory_fit_state *st)
{
    const struct fit_problem *p = &st->p;
    float *x = st->x;
    const int np = p->np;
    /* One matrix only (stack): the normal equations are rebuilt for each damping try. */
    float a[NP_MAX * NP_MAX], jtr[NP_MAX], diag[NP_MAX], step[NP_MAX];
    float trial[NP_MAX] = {0}; /* the parameters past np are never read, but defined */
    st->tries++;
    normal_equations(p, x, a, jtr);
    for (int k = 0; k < np; k++) {
        diag[k] = a[k * np + k];
        a[k * np + k] += st->lambda * diag[k] + 1e-12f;
        step[k] = -jtr[k];
    }
    if (linalg_cholesky_solve(a, step, np) != 0) {
        st->lambda *= 10.0f;
    } else {
        st->step_norm = 0.0f;
        for (int k = 0; k < np; k++) {
            trial[k] = x[k] + step[k];
            st->step_norm += step[k] * step[k];
        }
        float c = cost_of(p, trial);
        if (isfinite(c) && c <= st->cost) {
            memcpy(x, trial, sizeof(float) * (size_t)np);
            float gain = st->cost - c;
            st->cost = c;
            st->accepted = 1;
            st->lambda = fmaxf(st->lambda * 0.3f, 1e-7f);
            if (gain <= 1e-7f * st->cost + 1e-14f) {
                st->step_norm = 0.0f; /* converged: no measurable improvement */
            }
        } else {
            st->lambda *= 4.0f;
        }
    }
    if (!st->accepted && st->tries < 8) {
        return 1;   /* the next try of this iteration */
    }
    if (!st->accepted || st->step_norm < 1e-14f) {
        st->stopped = 1;
        return 0;
    }
    st->it++;
    st->tries = 0;
    st->accepted = 0;
    st->step_norm = 0.0f;
    if (st->it >= FACTORY_LM_MAX_ITER) {
        st->stopped = 1;
        return 0;
    }
    return 1;
}

/* The LM's end: iterations, and whether every parameter is determined. */
__attribute__((noinline)) static enum factory_reason lm_check(const struct factory_fit_state *st)
{
    float a[NP_MAX * NP_MAX], jtr[NP_MAX];
    normal_equations(&st->p, st->x, a, jtr);
    if (min_pivot(a, st->p.np) < MIN_PIVOT) {
        return FACTORY_FAIL_POOR_COVERAGE;
    }
    return FACTORY_OK;
}

/* Start: the on-site algebraic ellipsoid fit (temperature ignored), its symmetric W turned
 * into the lower-triangular L with LᵀL = W² in units where the magnitude is 1. */
__attribute__((noinline)) static enum factory_reason algebraic_start(const vec3f_t *v, const float *dt_c, int n,
                                                                     float m_known, float scale_guess, mat3f_t *l,
                                                                     vec3f_t *h, float *m_out, float *natural_m)
{
    struct ellipsoid_acc acc;
    ellipsoid_acc_init(&acc, scale_guess);
    for (int i = 0; i < n; i++) {
        if (!isfinite(dt_c[i]) || ellipsoid_acc_add(&acc, v[i]) != CAL_OK) {
            return FACTORY_FAIL_INVALID_INPUT;
        }
    }
    struct ellipsoid_solution sol;
    enum cal_reason cr = ellipsoid_fit_solve(&acc, m_known, &sol);
    if (cr != CAL_OK) {
        return from_cal_reason(cr);
    }
    const float m = (m_known > 0.0f) ? m_known : sol.natural_field_ut;
    /* |W(v − h)| = field_ut; in u = v/M units |(W·M/field)(u − h/M)| = 1. */
    const float ws = m / sol.field_ut;
    mat3f_t gram = mat3f_mul(&sol.w, &sol.w);
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            gram.m[r][c] *= ws * ws;
        }
    }
    if (factory_lower_from_gram(&gram, l) != 0) {
        return FACTORY_FAIL_NUMERICAL;
    }
    *h = sol.hard_iron_ut;
    *m_out = m;
    *natural_m = sol.natural_field_ut;
    return FACTORY_OK;
}

enum factory_reason factory_fit_sensor_begin(struct factory_fit_state *st, const vec3f_t *v, const float *dt_c, int n,
                                             float m_known, float scale_guess, int fit_offset_drift,
                                             int fit_gain_drift, struct factory_solve_work *work)
{
    st->stopped = 1;
    if (n < FACTORY_MIN_POSITIONS || n > FACTORY_MAX_POSITIONS) {
        return n < FACTORY_MIN_POSITIONS ? FACTORY_FAIL_TOO_FEW_POSITIONS : FACTORY_FAIL_INVALID_INPUT;
    }
    mat3f_t l;
    vec3f_t h0;
    float m = 0.0f, natural_m = 0.0f;
    enum factory_reason sr = algebraic_start(v, dt_c, n, m_known, scale_guess, &l, &h0, &m, &natural_m);
    if (sr != FACTORY_OK) {
        return sr;
    }
    const float inv_m = 1.0f / m;
    vec3f_t *u = work->u;
    float *tau = work->tau;
    for (int i = 0; i < n; i++) {
        u[i] = vec3f_scale(v[i], inv_m);
        tau[i] = dt_c[i] / FACTORY_TEMP_SCALE_C;
    }
    struct fit_problem p = {u, tau, n, 9 + 3 * (fit_offset_drift != 0) + 3 * (fit_gain_drift != 0),
                            fit_offset_drift != 0, fit_gain_drift != 0};
    float x[NP_MAX] = {l.m[0][0], l.m[1][0], l.m[1][1], l.m[2][0], l.m[2][1], l.m[2][2],
                       h0.x * inv_m, h0.y * inv_m, h0.z * inv_m};
    st->p = p;
    memcpy(st->x, x, sizeof x);
    st->m = m;
    st->natural_m = natural_m;
    st->cost = cost_of(&st->p, st->x);
    if (!isfinite(st->cost)) {
        return FACTORY_FAIL_NUMERICAL;
    }
    st->lambda = 1e-3f;
    st->it = 0;
    st->tries = 0;
    st->accepted = 0;
    st->step_norm = 0.0f;
    st->stopped = 0;
    return FACTORY_OK;
}

int factory_fit_sensor_iterate(struct factory_fit_state *st)
{
    return st->stopped ? 0 : lm_try(st);
}

enum factory_reason factory_fit_sensor_finish(const struct factory_fit_state *st, struct factory_sensor_fit *out)
{
    const struct fit_problem *pp = &st->p;
    const float *x = st->x;
    const float m = st->m;
    const int n = pp->n;
    enum factory_reason fr = lm_check(st);
    if (fr != FACTORY_OK) {
        return fr;
    }
    for (int k = 0; k < pp->np; k++) {
        if (!isfinite(x[k])) {
            return FACTORY_FAIL_NUMERICAL;
        }
    }
    memset(out, 0, sizeof *out);
    out->l = l_of(x);
    out->h_out = vec3f_scale(vec3f(x[6], x[7], x[8]), m);
    if (pp->drift_offset) {
        out->e_per_c = vec3f_scale(vec3f(x[9], x[10], x[11]), m / FACTORY_TEMP_SCALE_C);
    }
    if (pp->drift_gain) {
        const float *g = &x[9 + 3 * pp->drift_offset];
        out->gamma_per_c = vec3f_scale(vec3f(g[0], g[1], g[2]), 1.0f / FACTORY_TEMP_SCALE_C);
    }
    out->m = m;
    out->natural_m = st->natural_m;
    out->rms = sqrtf(cost_of(pp, x) / (float)n) * m;
    out->iterations = st->it + 1;
    return FACTORY_OK;
}

enum factory_reason factory_fit_sensor(const vec3f_t *v, const float *dt_c, int n, float m_known,
                                       float scale_guess, int fit_offset_drift, int fit_gain_drift,
                                       struct factory_solve_work *work, struct factory_sensor_fit *out)
{
    struct factory_fit_state st;
    enum factory_reason r = factory_fit_sensor_begin(&st, v, dt_c, n, m_known, scale_guess, fit_offset_drift,
                                                     fit_gain_drift, work);
    if (r != FACTORY_OK) {
        return r;
    }
    while (factory_fit_sensor_iterate(&st)) {
    }
    return factory_fit_sensor_finish(&st, out);
}

vec3f_t factory_fit_apply(const struct factory_sensor_fit *f, vec3f_t v, float dt_c)
{
    vec3f_t g = f->gamma_per_c;
    vec3f_t s = vec3f(v.x * (1.0f + g.x * dt_c), v.y * (1.0f + g.y * dt_c), v.z * (1.0f + g.z * dt_c));
    vec3f_t d = vec3f_sub(vec3f_sub(s, f->h_out), vec3f_scale(f->e_per_c, dt_c));
    return mat3f_mul_vec(&f->l, d);
}
