/* Dip-invariant rotation from streamed moments of g⊗m (cal_rotation_acc.h). */
#include "calib/cal_rotation_acc.h"
#include "calib/angles.h"
#include "calib/ellipsoid_fit.h"
#include "calib/linalg.h"
#include "calib/rotation.h"

#include <math.h>
#include <string.h>

#define N_TERMS CAL_ROTATION_ACC_TERMS_STATIC /* the most columns */
#define MAX_ITER 10

/* The triangle and means of either form, from its head (the first member of both). */
static float *tri_of(struct cal_rotation_acc_head *h)
{
    return h->static_points ? ((struct cal_rotation_acc_static *)(void *)h)->r : ((struct cal_rotation_acc *)(void *)h)->r;
}

static float *mean_of(struct cal_rotation_acc_head *h)
{
    return h->static_points ? ((struct cal_rotation_acc_static *)(void *)h)->mean
                            : ((struct cal_rotation_acc *)(void *)h)->mean;
}

static const float *ctri_of(const struct cal_rotation_acc_head *h)
{
    return h->static_points ? ((const struct cal_rotation_acc_static *)(const void *)h)->r
                            : ((const struct cal_rotation_acc *)(const void *)h)->r;
}

static const float *cmean_of(const struct cal_rotation_acc_head *h)
{
    return h->static_points ? ((const struct cal_rotation_acc_static *)(const void *)h)->mean
                            : ((const struct cal_rotation_acc *)(const void *)h)->mean;
}

void cal_rotation_acc_init(struct cal_rotation_acc *acc, float field_scale_ut)
{
    memset(acc, 0, sizeof *acc);
    acc->h.scale_ut = ellipsoid_scale_ut(field_scale_ut);
    acc->h.terms = CAL_ROTATION_ACC_TERMS;
}

void cal_rotation_acc_static_init(struct cal_rotation_acc_static *acc, float field_scale_ut)
{
    memset(acc, 0, sizeof *acc);
    acc->h.scale_ut = ellipsoid_scale_ut(field_scale_ut);
    acc->h.terms = CAL_ROTATION_ACC_TERMS_STATIC;
    acc->h.static_points = 1;
}

static enum cal_reason add(struct cal_rotation_acc_head *acc, vec3f_t mag_ut, vec3f_t acc_g);

enum cal_reason cal_rotation_acc_add(struct cal_rotation_acc *acc, vec3f_t mag_ut, vec3f_t acc_g)
{
    return add(&acc->h, mag_ut, acc_g);
}

enum cal_reason cal_rotation_acc_static_add(struct cal_rotation_acc_static *acc, vec3f_t mag_ut, vec3f_t acc_g)
{
    return add(&acc->h, mag_ut, acc_g);
}

static enum cal_reason add(struct cal_rotation_acc_head *acc, vec3f_t mag_ut, vec3f_t acc_g)
{
    float na = vec3f_is_finite(acc_g) ? vec3f_norm(acc_g) : 0.0f;
    if (!ellipsoid_sample_ok(mag_ut) || !(na > 0.0f) || !isfinite(na)) {
        return CAL_FAIL_INVALID_INPUT;
    }
    if (!(fabsf(na - 1.0f) <= CAL_ROTATION_ACC_GATE_G)) {
        acc->skipped++;
        return CAL_OK;
    }
    if (!acc->centre_set) {
        acc->centre_ut = mag_ut;
        acc->centre_set = 1;
    }
    vec3f_t u = vec3f_scale(vec3f_sub(mag_ut, acc->centre_ut), 1.0f / acc->scale_ut);
    vec3f_t g = acc->static_points ? acc_g : vec3f_scale(acc_g, 1.0f / na);
    const float gv[3] = {g.x, g.y, g.z}, uv[3] = {u.x, u.y, u.z};
    float z[N_TERMS];
    for (int j = 0; j < 3; j++) {
        for (int k = 0; k < 3; k++) {
            z[3 * j + k] = gv[j] * uv[k];
        }
        z[9 + j] = gv[j];
        z[12 + j] = uv[j];
    }
    /* ellipsoid_fit.h's quadratic φ terms */
    z[15] = u.x * u.x, z[16] = u.y * u.y, z[17] = u.z * u.z;
    z[18] = 2.0f * u.x * u.y, z[19] = 2.0f * u.x * u.z, z[20] = 2.0f * u.y * u.z;
    const int nt = acc->terms;
    /* Welford: scatter grows by ((n−1)/n)·d·dᵀ, d = z − previous mean. */
    acc->count++;
    float n = (float)acc->count;
    float row[N_TERMS];
    float f = sqrtf((n - 1.0f) / n);
    float *mean = mean_of(acc);
    for (int t = 0; t < nt; t++) {
        float d = z[t] - mean[t];
        row[t] = f * d;
        mean[t] += d / n;
    }
    if (acc->count > 1) {
        linalg_qr_add_row(tri_of(acc), nt, row);
    }
    float dev = na - 1.0f;
    acc->dev_sum += dev;
    acc->dev_sq += dev * dev;
    acc->batch_sum += dev;
    if (++acc->batch_n == CAL_ROTATION_ACC_BATCH) {
        float bm = acc->batch_sum / (float)CAL_ROTATION_ACC_BATCH;
        acc->batch_mean_sum += bm;
        acc->batch_mean_sq += bm * bm;
        acc->batches++;
        acc->batch_sum = 0.0f;
        acc->batch_n = 0;
    }
    return CAL_OK;
}

/* w(X): the coefficients of z in (g − b)ᵀ·X·W·(m − h)/M, and its constant part (−bᵀ·X·W·
 * (c0 − h)/M, which centring removes but the dip keeps). The u columns carry
 * −(s0/M)·(XW)ᵀb; without them (continuous accumulators) b is zero. With sin_dip finite
 * (static accumulators), the radial term −sin(dip)·ρ² /2 is added on the u and quadratic
 * columns (its constant part is removed by the centring). */
static float coefficients_radial(const struct cal_rotation_acc_head *acc, const mat3f_t *x, const mat3f_t *w, vec3f_t h,
                                 float field_ut, vec3f_t b, float sin_dip, float *coef);

static float coefficients(const struct cal_rotation_acc_head *acc, const mat3f_t *x, const mat3f_t *w, vec3f_t h,
                          float field_ut, vec3f_t b, float *coef)
{
    return coefficients_radial(acc, x, w, h, field_ut, b, NAN, coef);
}

static float coefficients_radial(const struct cal_rotation_acc_head *acc, const mat3f_t *x, const mat3f_t *w, vec3f_t h,
                                 float field_ut, vec3f_t b, float sin_dip, float *coef)
{
    mat3f_t xw = mat3f_mul(x, w);
    vec3f_t k = mat3f_mul_vec(&xw, vec3f_sub(acc->centre_ut, h));
    const float kv[3] = {k.x, k.y, k.z};
    float s0 = acc->scale_ut / field_ut;
    vec3f_t xwb = mat3f_tmul_vec(&xw, b);
    const float bv[3] = {xwb.x, xwb.y, xwb.z};
    for (int j = 0; j < 3; j++) {
        for (int c = 0; c < 3; c++) {
            coef[3 * j + c] = s0 * xw.m[j][c];
        }
        coef[9 + j] = kv[j] / field_ut;
        coef[12 + j] = -s0 * bv[j];
    }
    for (int t = 15; t < N_TERMS; t++) {
        coef[t] = 0.0f;
    }
    if (acc->terms == CAL_ROTATION_ACC_TERMS_STATIC && isfinite(sin_dip)) {
        /* ρ² = φ(u)·q: q of WᵀW/M² about c0 (ellipsoid_moments.h), u columns 2·q_lin. */
        mat3f_t qf = mat3f_mul(w, w);
        vec3f_t e = vec3f_scale(vec3f_sub(acc->centre_ut, h), 1.0f / field_ut);
        vec3f_t qe = mat3f_mul_vec(&qf, e);
        const float qev[3] = {qe.x, qe.y, qe.z};
        const float q6[6] = {s0 * s0 * qf.m[0][0], s0 * s0 * qf.m[1][1], s0 * s0 * qf.m[2][2],
                             s0 * s0 * qf.m[0][1], s0 * s0 * qf.m[0][2], s0 * s0 * qf.m[1][2]};
        for (int j = 0; j < 3; j++) {
            coef[12 + j] -= 0.5f * sin_dip * 2.0f * s0 * qev[j];
        }
        for (int t = 0; t < 6; t++) {
            coef[15 + t] = -0.5f * sin_dip * q6[t];
        }
    }
    return -vec3f_dot(b, k) / field_ut;
}

/* T·coef (T the packed upper triangle of nt columns; out[nt..] zero). */
static void tri_mul(const float *r, int nt, const float *coef, float *out)
{
    linalg_tri_mul(r, nt, coef, out);
    for (int i = nt; i < N_TERMS; i++) {
        out[i] = 0.0f;
    }
}

static float dotn(const float *a, const float *b, int nt)
{
    float s = 0.0f;
    for (int i = 0; i < nt; i++) {
        s += a[i] * b[i];
    }
    return s;
}

/* Residual vector e = T·w(R) and Jacobian columns T·w(R·[e_k]×); 3×3 normal matrix of
 * the angles normalised by n·cos², its gradient, and Σ r². */
static float normal_equations(const struct cal_rotation_acc_head *acc, const mat3f_t *rot, const mat3f_t *w, vec3f_t h,
                              float field_ut, vec3f_t b, float sin_dip, float norm, float *nm, float *grad)
{
    const int nt = acc->terms;
    float coef[N_TERMS], e[N_TERMS], jc[3][N_TERMS];
    (void)coefficients_radial(acc, rot, w, h, field_ut, b, sin_dip, coef);
    const float *r = ctri_of(acc);
    tri_mul(r, nt, coef, e);
    for (int k = 0; k < 3; k++) {
        mat3f_t gk = {{{0}}};
        /* [e_k]×: the derivative of R·exp([δ]×) along δ_k at δ = 0 is R·[e_k]×. */
        int ia = (k + 1) % 3, ib = (k + 2) % 3;
        gk.m[ia][ib] = -1.0f;
        gk.m[ib][ia] = 1.0f;
        mat3f_t rg = mat3f_mul(rot, &gk);
        float ck[N_TERMS];
        (void)coefficients(acc, &rg, w, h, field_ut, b, ck);
        tri_mul(r, nt, ck, jc[k]);
    }
    for (int a = 0; a < 3; a++) {
        grad[a] = dotn(jc[a], e, nt) / norm;
        for (int c = a; c < 3; c++) {
            /* symmetric: the same products summed in the same order either way round */
            nm[3 * a + c] = dotn(jc[a], jc[c], nt) / norm;
            nm[3 * c + a] = nm[3 * a + c];
        }
    }
    return dotn(e, e, nt);
}

enum cal_reason cal_rotation_acc_solve(const struct cal_rotation_acc *acc, const mat3f_t *w, vec3f_t h,
                                       float field_ut, int max_iter, struct cal_rotation_result *out,
                                       float *std_err_deg)
{
    return cal_rotation_acc_solve_acc_offset(&acc->h, w, h, field_ut, vec3f(0.0f, 0.0f, 0.0f), max_iter, out,
                                             std_err_deg);
}

enum cal_reason cal_rotation_acc_solve_acc_offset(const struct cal_rotation_acc_head *acc, const mat3f_t *w, vec3f_t h,
                                                  float field_ut, vec3f_t b, int max_iter,
                                                  struct cal_rotation_result *out, float *std_err_deg)
{
    cal_rotation_result_reset(out);
    if (std_err_deg) {
        *std_err_deg = INFINITY;
    }
    if (acc->count < CAL_ROTATION_ACC_TERMS) {
        return CAL_FAIL_TOO_FEW_POINTS;
    }
    if (!(field_ut > 0.0f) || !isfinite(field_ut) || !vec3f_is_finite(b) ||
        (!acc->static_points && (b.x != 0.0f || b.y != 0.0f || b.z != 0.0f))) {
        return CAL_FAIL_INVALID_INPUT;
    }
    const int nt = acc->terms;
    if (max_iter > MAX_ITER) {
        max_iter = MAX_ITER;
    }
    mat3f_t rot = mat3f_identity();
    float coef[N_TERMS];
    float s = coefficients(acc, &rot, w, h, field_ut, b, coef) + dotn(coef, cmean_of(acc), nt);
    float cos2 = fmaxf(1.0f - s * s, 1e-4f);
    float n = (float)acc->count;
    float nm[9], grad[3], vec[9], eig[3];
    for (int it = 0; it < max_iter; it++) {
        normal_equations(acc, &rot, w, h, field_ut, b, s, n * cos2, nm, grad);
        if (linalg_sym_eigen(nm, vec, eig, 3) != 0) {
            return CAL_FAIL_NUMERICAL;
        }
        vec3f_t delta = vec3f(0.0f, 0.0f, 0.0f);
        for (int k = 0; k < 3; k++) {
            if (eig[k] < CAL_ROTATION_MIN_INFO) {
                continue;   /* unobserved axis: stays where it is */
            }
            float proj = vec[0 * 3 + k] * grad[0] + vec[1 * 3 + k] * grad[1] + vec[2 * 3 + k] * grad[2];
            float c = -proj / eig[k];
            delta = vec3f_add(delta, vec3f(c * vec[0 * 3 + k], c * vec[1 * 3 + k], c * vec[2 * 3 + k]));
        }
        if (!vec3f_is_finite(delta)) {
            return CAL_FAIL_NUMERICAL;
        }
        mat3f_t dr = cal_rotation_from_vector(delta);
        rot = mat3f_mul(&rot, &dr);
        s = coefficients(acc, &rot, w, h, field_ut, b, coef) + dotn(coef, cmean_of(acc), nt);
        cos2 = fmaxf(1.0f - s * s, 1e-4f);
        if (vec3f_norm(delta) < 1e-7f) {
            break;
        }
    }
    float ss = normal_equations(acc, &rot, w, h, field_ut, b, s, n * cos2, nm, grad);
    if (linalg_sym_eigen(nm, vec, eig, 3) != 0 || !isfinite(ss)) {
        return CAL_FAIL_NUMERICAL;
    }
    int observed = cal_rotation_observed_axes(eig);
    float angle_deg = rotation_angle_deg(&rot);
    if (!(angle_deg <= CAL_ROTATION_MAX_DEG) || !(fabsf(s) < 1.0f)) {
        return CAL_FAIL_NUMERICAL;
    }
    float rms = sqrtf(fmaxf(ss, 0.0f) / n);
    /* Four unknowns (three angles and the dip) absorbed by the fit: matters for points. */
    float rms_unbiased = rms * sqrtf(n / fmaxf(n - 4.0f, 1.0f));
    if (std_err_deg) {
        /* Var(δ) = σ²·(JᵀJ)⁻¹; the normalised information along the weakest observed axis. */
        float info = INFINITY;
        for (int k = 0; k < 3; k++) {
            if (eig[k] >= CAL_ROTATION_MIN_INFO) {
                info = fminf(info, eig[k]);
            }
        }
        float n_eff = n;
        if (acc->batches >= 4) {
            float mean = acc->dev_sum / n;
            float var = fmaxf(acc->dev_sq / n - mean * mean, 0.0f);
            float nb = (float)acc->batches;
            float bmean = acc->batch_mean_sum / nb;
            float bvar = fmaxf((acc->batch_mean_sq - nb * bmean * bmean) / (nb - 1.0f), 0.0f);
            float lr_var = (float)CAL_ROTATION_ACC_BATCH * bvar;
            if (lr_var > var && lr_var > 0.0f) {
                n_eff = n * var / lr_var;
            }
        }
        *std_err_deg = (observed > 0) ? DEG_PER_RAD * rms_unbiased / sqrtf(n_eff * cos2 * info) : INFINITY;
    }
    out->r = rot;
    out->sin_dip = s;
    out->dip_deg = asinf(s) * DEG_PER_RAD;
    out->info_min = eig[0];
    out->info_max = eig[2];
    out->observed_axes = observed;
    out->residual_rms = rms;
    out->angle_deg = angle_deg;
    return CAL_OK;
}
