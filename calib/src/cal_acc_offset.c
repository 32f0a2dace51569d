/* On-site accelerometer offsets from the moments of static points (|a − b| = 1 g). */
#include "calib/cal_acc_offset.h"
#include "calib/linalg.h"

#include <math.h>
#include <string.h>

#define GN_STEPS 4

void cal_acc_offset_init(struct cal_acc_offset_acc *acc)
{
    memset(acc, 0, sizeof *acc);
}

int cal_acc_offset_add(struct cal_acc_offset_acc *acc, vec3f_t a)
{
    if (!vec3f_is_finite(a)) {
        return -1;
    }
    float len2 = vec3f_dot(a, a);
    if (!(len2 > 0.25f && len2 < 2.25f)) {
        return -1;
    }
    float s = len2 - 1.0f;
    const float v[3] = {a.x, a.y, a.z};
    for (int i = 0; i < 3; i++) {
        acc->sum_a[i] += v[i];
        acc->sum_as[i] += v[i] * s;
    }
    acc->sum_aa[0] += a.x * a.x;
    acc->sum_aa[1] += a.y * a.y;
    acc->sum_aa[2] += a.z * a.z;
    acc->sum_aa[3] += a.x * a.y;
    acc->sum_aa[4] += a.x * a.z;
    acc->sum_aa[5] += a.y * a.z;
    acc->sum_s += s;
    acc->sum_ss += s * s;
    acc->n++;
    return 0;
}

/* Σaaᵀ as a full 3x3 (row-major). */
static void full_aa(const struct cal_acc_offset_acc *acc, float m[9])
{
    const float *q = acc->sum_aa;
    m[0] = q[0], m[1] = q[3], m[2] = q[4];
    m[3] = q[3], m[4] = q[1], m[5] = q[5];
    m[6] = q[4], m[7] = q[5], m[8] = q[2];
}

/* N = Σ(a − b)(a − b)ᵀ from the moments. */
static void normal_matrix(const struct cal_acc_offset_acc *acc, const float b[3], float nm[9])
{
    full_aa(acc, nm);
    const float n = (float)acc->n;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            nm[i * 3 + j] += -b[i] * acc->sum_a[j] - acc->sum_a[i] * b[j] + n * b[i] * b[j];
        }
    }
}

/* Σ r_i² with r_i = s_i − 2aᵢᵀb + |b|², expanded over the moments. */
static float residual_sum(const struct cal_acc_offset_acc *acc, const float b[3])
{
    float aa[9];
    full_aa(acc, aa);
    float bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    float b_aa_b = 0.0f, b_as = 0.0f, b_a = 0.0f;
    for (int i = 0; i < 3; i++) {
        b_as += b[i] * acc->sum_as[i];
        b_a += b[i] * acc->sum_a[i];
        for (int j = 0; j < 3; j++) {
            b_aa_b += b[i] * aa[i * 3 + j] * b[j];
        }
    }
    const float n = (float)acc->n;
    /* (s − 2aᵀb + c)², c = |b|²: s² + 4(aᵀb)² + c² − 4s·aᵀb + 2cs − 4c·aᵀb */
    float sum = acc->sum_ss + 4.0f * b_aa_b + n * bb * bb - 4.0f * b_as + 2.0f * bb * acc->sum_s - 4.0f * bb * b_a;
    return fmaxf(sum, 0.0f);
}

static void not_estimated(struct cal_acc_offset_result *out, enum cal_acc_offset_status why)
{
    out->status = why;
    out->offset_sensor_g = vec3f(0.0f, 0.0f, 0.0f);
}

void cal_acc_offset_solve(const struct cal_acc_offset_acc *acc, float noise_floor_g,
                          struct cal_acc_offset_result *out)
{
    out->span = 0.0f;
    out->std_err_g = INFINITY;
    out->residual_rms_g = NAN;
    if (acc->n < CAL_ACC_OFFSET_MIN_POINTS) {
        not_estimated(out, CAL_ACC_OFFSET_TOO_FEW);
        return;
    }
    const float n = (float)acc->n;
    float b[3] = {0.0f, 0.0f, 0.0f};
    float nm[9];
    for (int step = 0; step < GN_STEPS; step++) {
        /* Jᵢ = −2(aᵢ − b): JᵀJ = 4N, Jᵀr = −2 Σ(aᵢ − b) rᵢ; step δ = ½ N⁻¹ Σ(aᵢ − b) rᵢ. */
        float aa[9];
        full_aa(acc, aa);
        float bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
        float b_a = b[0] * acc->sum_a[0] + b[1] * acc->sum_a[1] + b[2] * acc->sum_a[2];
        float sum_r = acc->sum_s - 2.0f * b_a + n * bb;
        float rhs[3];
        for (int i = 0; i < 3; i++) {
            const int r0 = 3 * i;
            float aa_b = aa[r0] * b[0] + aa[r0 + 1] * b[1] + aa[r0 + 2] * b[2];
            float sum_ar = acc->sum_as[i] - 2.0f * aa_b + bb * acc->sum_a[i];
            rhs[i] = 0.5f * (sum_ar - b[i] * sum_r);
        }
        normal_matrix(acc, b, nm);
        if (linalg_cholesky_solve(nm, rhs, 3) != 0) {
            not_estimated(out, CAL_ACC_OFFSET_NARROW);
            return;
        }
        for (int i = 0; i < 3; i++) {
            b[i] += rhs[i];
        }
    }
    if (!(isfinite(b[0]) && isfinite(b[1]) && isfinite(b[2]))) {
        not_estimated(out, CAL_ACC_OFFSET_IMPLAUSIBLE);
        return;
    }
    /* Coverage: the smallest eigenvalue of the (per-point) normal matrix. */
    float vec[9], eig[3];
    normal_matrix(acc, b, nm);
    for (int i = 0; i < 9; i++) {
        nm[i] /= n;
    }
    if (linalg_sym_eigen(nm, vec, eig, 3) != 0) {
        not_estimated(out, CAL_ACC_OFFSET_IMPLAUSIBLE);
        return;
    }
    out->span = fmaxf(eig[0], 0.0f);
    /* Length error |a − b| − 1 ≈ r/2; its noise σ (at least the known floor) gives
     * Cov(b) = σ²·N⁻¹, weakest axis σ/√(n·λmin). */
    float rms = 0.5f * sqrtf(residual_sum(acc, b) / n);
    out->residual_rms_g = rms;
    float sigma = fmaxf(rms * sqrtf(n / fmaxf(n - 3.0f, 1.0f)), fmaxf(noise_floor_g, 0.0f));
    out->std_err_g = (out->span > 0.0f) ? sigma / sqrtf(n * out->span) : INFINITY;
    float blen = sqrtf(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    if (out->span < CAL_ACC_OFFSET_MIN_SPAN) {
        not_estimated(out, CAL_ACC_OFFSET_NARROW);
    } else if (!(blen <= CAL_ACC_OFFSET_MAX_G) || !(rms <= CAL_ACC_OFFSET_MAX_RESIDUAL_G)) {
        not_estimated(out, CAL_ACC_OFFSET_IMPLAUSIBLE);
    } else if (!(out->std_err_g <= CAL_ACC_OFFSET_MAX_STD_ERR_G)) {
        not_estimated(out, CAL_ACC_OFFSET_UNCERTAIN);
    } else {
        out->status = CAL_ACC_OFFSET_ESTIMATED;
        out->offset_sensor_g = vec3f(b[0], b[1], b[2]);
    }
}
