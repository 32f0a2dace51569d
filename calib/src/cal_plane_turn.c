/* O(1) state of a PLANE_CIRCLE turn (cal_plane_turn.h). */
#include "calib/cal_plane_turn.h"

#include <math.h>
#include <string.h>

#include "calib/linalg.h"

void cal_turn_bins_init(struct cal_turn_bins *b)
{
    memset(b, 0, sizeof *b);
}

static int bin_set(const struct cal_turn_bins *b, int k)
{
    return (int)((b->bits[k / 32] >> (unsigned)(k % 32)) & 1u);
}

void cal_turn_bins_fill(struct cal_turn_bins *b, float lo_deg, float hi_deg)
{
    if (!isfinite(lo_deg) || !isfinite(hi_deg) || !(hi_deg >= lo_deg)) {
        return;
    }
    if (hi_deg - lo_deg >= 360.0f) {
        lo_deg = 0.0f;
        hi_deg = 360.0f;
    }
    /* First bin centre at or above lo: centres at (k + ½)·BIN, k any integer. Unwrapped
     * angles stay far inside int range (a turn is a few revolutions). */
    if (!(fabsf(lo_deg) < 1e6f) || !(fabsf(hi_deg) < 1e6f)) {
        return;
    }
    const int first = (int)ceilf(lo_deg / CAL_TURN_BIN_DEG - 0.5f);
    for (int k = first; k < first + CAL_TURN_BINS && ((float)k + 0.5f) * CAL_TURN_BIN_DEG <= hi_deg; k++) {
        int i = k % CAL_TURN_BINS;
        if (i < 0) {
            i += CAL_TURN_BINS;
        }
        b->bits[i / 32] |= 1u << (unsigned)(i % 32);
    }
}

float cal_turn_bins_gap_deg(const struct cal_turn_bins *b)
{
    int longest = 0, run = 0, any = 0;
    /* Twice round: a run across bin 0 is counted whole. */
    for (int k = 0; k < 2 * CAL_TURN_BINS; k++) {
        if (bin_set(b, k % CAL_TURN_BINS)) {
            any = 1;
            run = 0;
        } else {
            run++;
            longest = (run > longest) ? run : longest;
        }
    }
    if (!any) {
        return 360.0f;
    }
    return (float)longest * CAL_TURN_BIN_DEG;
}

float cal_turn_bins_coverage_pct(const struct cal_turn_bins *b)
{
    int n = 0;
    for (int k = 0; k < CAL_TURN_BINS; k++) {
        n += bin_set(b, k);
    }
    return 100.0f * (float)n / (float)CAL_TURN_BINS;
}

void cal_plane_level_acc_init(struct cal_plane_level_acc *a)
{
    memset(a, 0, sizeof *a);
}

void cal_plane_level_acc_add(struct cal_plane_level_acc *a, vec3f_t mag_carrier_ut, vec3f_t acc_carrier_g)
{
    float na = vec3f_norm(acc_carrier_g);
    if (!(na > 0.0f) || !isfinite(na) || !vec3f_is_finite(mag_carrier_ut)) {
        return;
    }
    vec3f_t g = vec3f_scale(acc_carrier_g, 1.0f / na);
    a->vert_sum_ut += vec3f_dot(g, mag_carrier_ut);
    a->down_carrier_sum = vec3f_add(a->down_carrier_sum, g);
    a->n++;
}

void cal_plane_turn_make(const struct cal_turn_bins *bins, const struct cal_plane_level_acc *level,
                         float tilt_max_deg, struct cal_plane_turn *out)
{
    out->n = level->n;
    out->tilt_max_deg = tilt_max_deg;
    out->gap_deg = cal_turn_bins_gap_deg(bins);
    out->coverage_pct = cal_turn_bins_coverage_pct(bins);
    float inv = (level->n > 0) ? 1.0f / (float)level->n : NAN;
    out->mean_vert_ut = level->vert_sum_ut * inv;
    out->mean_down_carrier = vec3f_scale(level->down_carrier_sum, inv);
    out->hz_roll_ut = 0.0f;
}

float cal_ellipse_residual_rms_ut(const struct ellipse_acc *acc, const struct ellipse_solution *sol)
{
    if (acc->count <= 0 || !(sol->radius_ut > 0.0f)) {
        return NAN;
    }
    /* |W2(p − h2)|² − R² in u = (p − c0)/s on φ = [x², 2xy, y², 2x, 2y, 1], over 2R. */
    const float s = acc->scale_ut, r = sol->radius_ut;
    const float w00 = sol->w[0][0], w01 = sol->w[0][1], w10 = sol->w[1][0], w11 = sol->w[1][1];
    const float m00 = w00 * w00 + w10 * w10, m01 = w00 * w01 + w10 * w11, m11 = w01 * w01 + w11 * w11;
    const float dx = (sol->hard_x_ut - acc->centre_x_ut) / s, dy = (sol->hard_y_ut - acc->centre_y_ut) / s;
    const float mdx = m00 * dx + m01 * dy, mdy = m01 * dx + m11 * dy;
    const float k = s * s / (2.0f * r);
    const float v[ELLIPSE_TERMS] = {k * m00, k * m01, k * m11, -k * mdx, -k * mdy,
                                    k * (dx * mdx + dy * mdy) - r / 2.0f};
    float rv[ELLIPSE_TERMS];
    linalg_tri_mul(acc->r, ELLIPSE_TERMS, v, rv);
    float ss = 0.0f;
    for (int i = 0; i < ELLIPSE_TERMS; i++) {
        ss += rv[i] * rv[i];
    }
    return sqrtf(ss / (float)acc->count);
}

float cal_plane_mean_field_sq_ut2(const struct ellipsoid_acc *acc, const struct onsite_params *p)
{
    if (acc->count <= 0) {
        return NAN;
    }
    /* |A·m + c|² with m = c0 + s·u: s²·uᵀQu + 2s·kᵀu + const, Q = AᵀA, k = Q·c0 + Aᵀc. */
    const float s = acc->scale_ut;
    const mat3f_t at = mat3f_transpose(&p->a);
    const mat3f_t q = mat3f_mul(&at, &p->a);
    const vec3f_t atc = mat3f_mul_vec(&at, p->c);
    const vec3f_t k = vec3f_add(mat3f_mul_vec(&q, acc->centre_ut), atc);
    const vec3f_t c0 = acc->centre_ut;
    const float cst = vec3f_dot(c0, mat3f_mul_vec(&q, c0)) + 2.0f * vec3f_dot(atc, c0) + vec3f_dot(p->c, p->c);
    const float s2 = s * s;
    const float v[ELLIPSOID_TERMS] = {s2 * q.m[0][0], s2 * q.m[1][1], s2 * q.m[2][2], s2 * q.m[0][1],
                                      s2 * q.m[0][2], s2 * q.m[1][2], s * k.x, s * k.y, s * k.z, cst};
    /* Σ φ·v = (R·v)·(R·e_const): RᵀR = Σ φφᵀ and φ's last term is 1. */
    float e[ELLIPSOID_TERMS] = {0};
    e[ELLIPSOID_TERMS - 1] = 1.0f;
    float rv[ELLIPSOID_TERMS], re[ELLIPSOID_TERMS];
    linalg_tri_mul(acc->r, ELLIPSOID_TERMS, v, rv);
    linalg_tri_mul(acc->r, ELLIPSOID_TERMS, e, re);
    float sum = 0.0f;
    for (int i = 0; i < ELLIPSOID_TERMS; i++) {
        sum += rv[i] * re[i];
    }
    return sum / (float)acc->count;
}

int cal_plane_vertical_stats(const struct cal_rotation_acc *acc, const struct onsite_params *p, float *mean_ut,
                             float *var_ut2)
{
    *mean_ut = NAN;
    *var_ut2 = NAN;
    if (acc->h.count < 2) {
        return -1;
    }
    /* gᵀ(A·m + c) = Σ_jk s·A_jk·g_j·u_k + Σ_j (A·c0 + c)_j·g_j on z = [g⊗u, g]. */
    const float s = acc->h.scale_ut;
    const vec3f_t kc = vec3f_add(mat3f_mul_vec(&p->a, acc->h.centre_ut), p->c);
    const float kv[3] = {kc.x, kc.y, kc.z};
    float w[CAL_ROTATION_ACC_TERMS];
    for (int j = 0; j < 3; j++) {
        for (int k = 0; k < 3; k++) {
            w[3 * j + k] = s * p->a.m[j][k];
        }
        w[9 + j] = kv[j];
    }
    float mean = 0.0f;
    for (int t = 0; t < CAL_ROTATION_ACC_TERMS; t++) {
        mean += w[t] * acc->mean[t];
    }
    float tw[CAL_ROTATION_ACC_TERMS];
    linalg_tri_mul(acc->r, CAL_ROTATION_ACC_TERMS, w, tw);
    float ss = 0.0f;
    for (int t = 0; t < CAL_ROTATION_ACC_TERMS; t++) {
        ss += tw[t] * tw[t];
    }
    *mean_ut = mean;
    *var_ut2 = ss / (float)acc->h.count;
    return 0;
}
