/* Attitude-aware plane fit on a rolling deck (cal_plane_deck.h). */
#include "calib/cal_plane_deck.h"
#include "calib/angles.h"
#include "calib/cal_coverage.h"
#include "calib/cal_plane.h"
#include "calib/cal_plane_predict.h"
#include "calib/cal_plane_turn.h"
#include "calib/linalg.h"
#include "calib/trig.h"

#include <math.h>
#include <string.h>

#define NP CAL_DECK_PARAMS
#define N_MAG ELLIPSOID_TERMS
#define N_DIP CAL_ROTATION_ACC_TERMS
#define NCOL (NP + 1)
#define GN_ITER 8   /* per run, the DEBIAS run's too */
#define DEBIAS_CONTRACTION 1e-3f   /* converged: the step is this share of the first */
/* Converged: the step just taken was within this many standard errors (squared: ‖R·δ‖²
 * in the weighted rows' units); near the solution the runs contract ~0.3–0.5 per
 * iteration at the slowest, so what is left is ~0.1 of a standard error. A run ended by
 * the measured next step (below) leaves at most this much. */
#define STEP_SIGMA 0.25f
#define STEP_SIGMA_SQ (STEP_SIGMA * STEP_SIGMA)
/* Below this step (squared, standard errors) a run also asks whether the step was its last
 * (next_step_sigma): when what the next step leaves is within STEP_SIGMA, that step is
 * taken from the measurement and the run ends, without the fold that would only confirm
 * it (DEBIAS contracts 3–8 σ → 0.01–0.07 σ; plain runs, reweighted each iteration,
 * ~0.3–0.5). */
#define CHECK_SIGMA_SQ (10.0f * 10.0f)
/* Step control of the plain runs: at most this many halvings of a step that raises the
 * weighted cost by more than the slack (its units: one standard error of a step moves it
 * by ~1). The cost is ~2 per sample, and the two sums compared (the triangle's residual
 * column, weighted_cost) round differently by up to ~6e-7 of it (measured to 30 000
 * samples): the slack is COST_SLACK or COST_SLACK_REL of the cost. After the last halving
 * the step (1/64 of it) is taken unchecked. */
#define GN_HALVINGS 6
#define COST_SLACK 0.01f
#define COST_SLACK_REL 4e-6f
/* Weak prior (1 σ) on the vertical couplings and W33, and on hz (units of the scale). */
#define PRIOR_SIGMA_W 0.1f
#define PRIOR_SIGMA_HZ 0.5f
/* Weight of a prior that holds a term that is not determined. */
#define HOLD_WEIGHT 1e4f
#define SIGMA_FLOOR_UT 1e-3f

/* θ: W11, W12, W21, W22, W13, W23, W31, W32, W33, h/s (3). */
enum { T_W11, T_W12, T_W21, T_W22, T_W13, T_W23, T_W31, T_W32, T_W33, T_HX, T_HY, T_HZ };
/* Weak prior (1 σ, rad) on the rotation about the vertical, (W12 − W21)/2. */
#define PRIOR_SIGMA_ROT 0.05f




static void unpack(const struct cal_plane_deck_problem *p, const float *t, mat3f_t *w, vec3f_t *h)
{
    *w = (mat3f_t){{{t[T_W11], t[T_W12], t[T_W13]}, {t[T_W21], t[T_W22], t[T_W23]}, {t[T_W31], t[T_W32], t[T_W33]}}};
    *h = vec3f(p->s * t[T_HX], p->s * t[T_HY], p->s * t[T_HZ]);
}

/* Row and column in W of each W term of θ. */
static const unsigned char W_ROW[9] = {0, 0, 1, 1, 0, 1, 2, 2, 2};
static const unsigned char W_COL[9] = {0, 1, 0, 1, 2, 2, 0, 1, 2};

/* The quadric's 10 coefficients (ellipsoid_fit.h's order) from Q, Q·e and eᵀQe, times k. */
static void quadric_terms(const mat3f_t *q, vec3f_t qe, float eqe, float k, float *v)
{
    const float c[N_MAG] = {q->m[0][0], q->m[1][1], q->m[2][2], q->m[0][1], q->m[0][2], q->m[1][2],
                            -qe.x,      -qe.y,      -qe.z,      eqe};
    for (int i = 0; i < N_MAG; i++) {
        v[i] = k * c[i];
    }
}

/* Magnitude block before R_e: v, the quadric (|W(m − h)|² − F²)/(2F) in u = (m − c0)/se
 * (the block R_e·v is in µT per sample, ≈ the error of |b|), with Q = WᵀW and
 * e = (h − c0)/se. dv (NULL: not wanted): ∂v/∂θ_k in dv[k], analytic — v is quadratic in
 * each W term and in h, so these are exactly what central differences would give. */
static void mag_coeffs(const struct cal_plane_deck_problem *p, const float *t, float *v, float (*dv)[N_DIP])
{
    mat3f_t w;
    vec3f_t h;
    unpack(p, t, &w, &h);
    const float se = p->mag->scale_ut;
    const vec3f_t e = vec3f_scale(vec3f_sub(h, p->mag->centre_ut), 1.0f / se);
    const mat3f_t wt = mat3f_transpose(&w);
    const mat3f_t q = mat3f_mul(&wt, &w);
    const vec3f_t qe = mat3f_mul_vec(&q, e);
    const float k = se * se / (2.0f * p->field_ut);
    quadric_terms(&q, qe, vec3f_dot(e, qe) - p->field_ut * p->field_ut / (se * se), k, v);
    if (!dv) {
        return;
    }
    for (int n = 0; n <= T_W33; n++) {
        /* ∂Q/∂W_ij = e_j·w_iᵀ + w_i·e_jᵀ (w_i: row i of W). */
        const int i = W_ROW[n], j = W_COL[n];
        mat3f_t dq = {{{0.0f}}};
        for (int b = 0; b < 3; b++) {
            dq.m[j][b] += w.m[i][b];
            dq.m[b][j] += w.m[i][b];
        }
        const vec3f_t dqe = mat3f_mul_vec(&dq, e);
        quadric_terms(&dq, dqe, vec3f_dot(e, dqe), k, dv[n]);
    }
    const mat3f_t zero = {{{0.0f}}};
    const float ds = p->s / se;   /* ∂e/∂θ_h */
    const float qev[3] = {qe.x, qe.y, qe.z};
    for (int c = 0; c < 3; c++) {
        const vec3f_t dqe = vec3f(ds * q.m[0][c], ds * q.m[1][c], ds * q.m[2][c]);
        quadric_terms(&zero, dqe, 2.0f * ds * qev[c], k, dv[T_HX + c]);
    }
}

static void mag_block(const struct cal_plane_deck_problem *p, const float *t, float *out)
{
    float v[N_MAG];
    mag_coeffs(p, t, v, NULL);
    linalg_tri_mul(p->mag->r, N_MAG, v, out);
}

/* out += a·(column col of the packed upper triangle r of n columns): its rows 0..col. */
static void tri_col_axpy(const float *r, int n, int col, float a, float *out)
{
    int idx = col;   /* (0, col); (i + 1, col) is n − i − 1 further */
    for (int i = 0; i <= col; i++) {
        out[i] += a * r[idx];
        idx += n - i - 1;
    }
}

/* Dip block before T: c, the coefficients of gᵀ·W·(m − h) on [g⊗u, g] (the block T·c is
 * in µT; V centred out): sd·W by rows, then W·(c0 − h). jac (NULL: not wanted): the
 * block's Jacobian, T·∂c/∂θ_k in jac[k] (c is linear in each term). */
static void dip_coeffs(const struct cal_plane_deck_problem *p, const float *t, float *c, float (*jac)[N_DIP])
{
    mat3f_t w;
    vec3f_t h;
    unpack(p, t, &w, &h);
    const float sd = p->dip->h.scale_ut;
    const vec3f_t d = vec3f_sub(p->dip->h.centre_ut, h);
    const vec3f_t k = mat3f_mul_vec(&w, d);
    for (int j = 0; j < 3; j++) {
        for (int i = 0; i < 3; i++) {
            c[3 * j + i] = sd * w.m[j][i];
        }
    }
    c[9] = k.x;
    c[10] = k.y;
    c[11] = k.z;
    if (!jac) {
        return;
    }
    /* Each ∂c/∂θ_k has two or three terms, so T·∂c/∂θ_k is a sum of T's columns. */
    memset(jac, 0, sizeof(float) * NP * N_DIP);
    const float *r = p->dip->r;
    const float dv[3] = {d.x, d.y, d.z};
    for (int n = 0; n <= T_W33; n++) {
        const int i = W_ROW[n], j = W_COL[n];
        tri_col_axpy(r, N_DIP, 3 * i + j, sd, jac[n]);
        tri_col_axpy(r, N_DIP, 9 + i, dv[j], jac[n]);
    }
    for (int col = 0; col < 3; col++) {
        for (int a = 0; a < 3; a++) {
            tri_col_axpy(r, N_DIP, 9 + a, -p->s * w.m[a][col], jac[T_HX + col]);
        }
    }
}

static void dip_block(const struct cal_plane_deck_problem *p, const float *t, float *out)
{
    float c[N_DIP];
    dip_coeffs(p, t, c, NULL);
    linalg_tri_mul(p->dip->r, N_DIP, c, out);
}

static float sumsq(const float *v, int n)
{
    float s = 0.0f;
    for (int i = 0; i < n; i++) {
        s += v[i] * v[i];
    }
    return s;
}

/* A block's RMS per sample (µT) from its residual rows res (0: magnitude, 1: dip; the dip
 * rows are centred, one degree of freedom fewer). */
static float block_rms_of(const struct cal_plane_deck_problem *p, int dip, const float *res)
{
    const float n = dip ? (float)(p->dip->h.count > 1 ? p->dip->h.count - 1 : 1) : (float)p->mag->count;
    return sqrtf(sumsq(res, dip ? N_DIP : N_MAG) / n);
}

/* Block RMS per sample (µT) at θ. */
static void block_rms(const struct cal_plane_deck_problem *p, const float *t, float *rms_mag, float *rms_dip)
{
    float rm[N_MAG], rd[N_DIP];
    mag_block(p, t, rm);
    dip_block(p, t, rd);
    *rms_mag = block_rms_of(p, 0, rm);
    *rms_dip = block_rms_of(p, 1, rd);
}

/* One block's rows (0: magnitude, 1: dip) at θ, weighted, folded into tri: the block is
 * R·c(θ) with R the moments' triangle, so its Jacobian is R·∂c/∂θ (analytic). One block at
 * a time keeps the stack small. */
static void fold_block(const struct cal_plane_deck_problem *p, const float *t, int dip, float *tri)
{
    const int rows = dip ? N_DIP : N_MAG;
    const float weight = dip ? p->wd : p->wm;
    const float *r = dip ? p->dip->r : p->mag->r;
    float r0[N_DIP], j[NP][N_DIP];
    if (dip) {
        dip_coeffs(p, t, r0, j);
    } else {
        mag_coeffs(p, t, r0, j);
    }
    linalg_tri_mul(r, rows, r0, r0);
    for (int k = 0; !dip && k < NP; k++) {   /* dip_coeffs gives its Jacobian after T */
        linalg_tri_mul(r, rows, j[k], j[k]);
    }
    float row[NCOL];
    for (int i = 0; i < rows; i++) {
        for (int k = 0; k < NP; k++) {
            row[k] = weight * j[k][i];
        }
        row[NP] = weight * r0[i];
        linalg_qr_add_row(tri, NCOL, row);
    }
}

/* Fold the weighted data rows (and, with priors, the prior rows) at θ into a packed
 * NCOL-column triangle: columns 0..NP-1 the Jacobian, column NP the residual. */
static void build_mag(const struct cal_plane_deck_problem *p, const float *t, float *tri)
{
    memset(tri, 0, sizeof(float) * CAL_DECK_TRI);
    fold_block(p, t, 0, tri);
}

/* Prior row n at θ into row (n < NP: the prior on θ_n; n == NP: W12 = W21, no rotation
 * about the vertical). Returns 0 when that prior is off. */
static int prior_row(const struct cal_plane_deck_problem *p, const float *t, int n, float *row)
{
    memset(row, 0, sizeof(float) * NCOL);
    if (n < NP) {
        row[n] = p->prior_w[n];
        row[NP] = p->prior_w[n] * (t[n] - p->prior[n]);
        return p->prior_w[n] > 0.0f;
    }
    row[T_W12] = 0.5f * p->rot_w;
    row[T_W21] = -0.5f * p->rot_w;
    row[NP] = 0.5f * p->rot_w * (t[T_W12] - t[T_W21]);
    return p->rot_w > 0.0f;
}

static void add_priors(const struct cal_plane_deck_problem *p, const float *t, float *tri)
{
    float row[NCOL];
    for (int n = 0; n <= NP; n++) {
        if (prior_row(p, t, n, row)) {
            linalg_qr_add_row(tri, NCOL, row);
        }
    }
}

/* The rest of the rows: the dip rows, then the priors. (Two halves so that a solve-job step
 * holds one.) */
static void build_rest(const struct cal_plane_deck_problem *p, const float *t, float *tri)
{
    fold_block(p, t, 1, tri);
    add_priors(p, t, tri);
}

/* The weighted sum of squares the rows of build_mag + build_rest(with priors) have at θ
 * (the current weights). */
static float weighted_cost(const struct cal_plane_deck_problem *p, const float *t)
{
    float rm[N_MAG], rd[N_DIP], row[NCOL];
    mag_block(p, t, rm);
    dip_block(p, t, rd);
    float cost = p->wm * p->wm * sumsq(rm, N_MAG) + p->wd * p->wd * sumsq(rd, N_DIP);
    for (int n = 0; n <= NP; n++) {
        if (prior_row(p, t, n, row)) {
            cost += row[NP] * row[NP];
        }
    }
    return cost;
}

/* Inverse of the NP×NP leading upper triangle (row-major, upper). Returns -1 on a zero
 * pivot. */
static int tri_inverse(const float *tri, float inv[NP][NP])
{
    memset(inv, 0, sizeof(float) * NP * NP);
    const float *row[NP];   /* row i of the triangle from its diagonal */
    row[0] = tri;
    for (int i = 1; i < NP; i++) {
        row[i] = row[i - 1] + (NCOL - (i - 1));
    }
    for (int j = NP - 1; j >= 0; j--) {
        float d = row[j][0];
        if (!(fabsf(d) > 1e-20f)) {
            return -1;
        }
        inv[j][j] = 1.0f / d;
        for (int i = j - 1; i >= 0; i--) {
            float s = 0.0f;
            for (int k = i + 1; k <= j; k++) {
                s += row[i][k - i] * inv[k][j];
            }
            inv[i][j] = -s / row[i][0];
        }
    }
    return 0;
}

/* Standard errors from the triangle built at θ into sd[], and the rotation about the
 * vertical's, (W12 − W21)/2, returned in deg (its heading effect is itself); with cov, the
 * covariance too (packed upper triangle). The covariance is R⁻¹R⁻ᵀ, so each is a product
 * of rows of R⁻¹. cov may share the triangle's memory: the triangle is read (inverted)
 * first. Singular: sd and the rotation's INFINITY, cov 0. */
static float std_errors_from(const float *tri, float *sd, float *cov)
{
    float inv[NP][NP];
    if (tri_inverse(tri, inv) != 0) {
        for (int k = 0; k < NP; k++) {
            sd[k] = INFINITY;
        }
        if (cov) {
            memset(cov, 0, sizeof(float) * CAL_DECK_COV);
        }
        return INFINITY;
    }
    float rot_var = 0.0f;
    float *cij = cov;   /* (i, j) of the packed covariance, walked in order */
    for (int i = 0; i < NP; i++) {
        float s = 0.0f;
        for (int k = 0; k < NP; k++) {
            s += inv[i][k] * inv[i][k];
        }
        sd[i] = sqrtf(s);
        const float r = 0.5f * (inv[T_W12][i] - inv[T_W21][i]);
        rot_var += r * r;
        for (int j = i; cov && j < NP; j++) {
            float c = 0.0f;
            for (int k = 0; k < NP; k++) {
                c += inv[i][k] * inv[j][k];
            }
            *cij++ = c;
        }
    }
    return sqrtf(rot_var) * DEG_PER_RAD;
}

/* R_nc = Rz(ψ)·Ry(θ)·Rx(φ) (carrier → NED), angles in rad. */
static mat3f_t carrier_to_ned(float psi, float th, float ph)
{
    float cp = trig_cosf(psi), sp = trig_sinf(psi), ct = trig_cosf(th), st = trig_sinf(th), cf = trig_cosf(ph),
          sf = trig_sinf(ph);
    return (mat3f_t){{{cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf},
                      {sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf},
                      {-st, ct * sf, ct * cf}}};
}

/* Data-only determination: the heading effect of one standard error at the test tilt. */
static int determined(float std_theta, float effect_ut_per_unit, float horiz_ut)
{
    float effect_rad = std_theta * effect_ut_per_unit * trig_sinf(CAL_DECK_EVAL_TILT_DEG * RAD_PER_DEG) / horiz_ut;
    return isfinite(effect_rad) && effect_rad * DEG_PER_RAD <= CAL_DECK_TERM_MAX_DEG;
}

struct points_judgement {
    float scale;            /* applied to W: the horizontal field is the 2-D fit's again */
    float horiz_ut, vert_ut, residual_rms_ut;
};

/* The turn through the correction b = W·(m − h), from the moments (no points): the RMS
 * horizontal field H = √(mean |b|² − mean (gᵀb)²), and the mean vertical V = gᵀb. F was
 * fixed from the start's vertical (the dip rows' W33 and hz, or W33 = 1 and hz from the
 * roll or its prior): a scale only, so *w is rescaled to the 2-D fit's horizontal field
 * horiz0 (as the level path reports it). The
 * residual is the horizontal magnitude's, from the fit's own magnitude and vertical
 * residuals (rm, rd: block_rms): to first order δh = (F·δ|b| − V·δv)/H, and with the correlation ρ = V/F that
 * field noise gives the two (δ|b| = b̂·n, δv = ĝ·n),
 *     δh² = (F²·rm² + V²·rd² − 2V²·rm·rd)/H² = rm² + (V/H)²·(rm − rd)²,
 * which is the noise itself for a clean fit and grows with V/H when the two residuals
 * disagree (a fit that keeps the magnitude but not the vertical, or the reverse). */
static void judge_turn(const struct cal_plane_deck_problem *p, mat3f_t *w, vec3f_t h, float horiz0, float rm,
                       float rd, struct points_judgement *out)
{
    struct onsite_params b;
    onsite_params_from_hard_soft(&b, w, h);
    float field_sq = cal_plane_mean_field_sq_ut2(p->mag, &b), vert = NAN, vert_var = NAN;
    (void)cal_plane_vertical_stats(p->dip, &b, &vert, &vert_var);
    float horiz = sqrtf(fmaxf(field_sq - vert * vert - vert_var, 0.0f));
    float c = (horiz > 0.0f && isfinite(horiz)) ? horiz0 / horiz : 1.0f;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            w->m[i][j] *= c;
        }
    }
    out->scale = c;
    out->horiz_ut = horiz * c;
    out->vert_ut = vert * c;
    const float vh = (horiz > 0.0f) ? vert / horiz : 0.0f;
    out->residual_rms_ut = c * sqrtf(rm * rm + vh * vh * (rm - rd) * (rm - rd));
}

static enum cal_reason fail(struct cal_result *io, enum cal_reason why)
{
    io->quality.reason = why;
    return why;
}

/* The work's outcome so far: a failure ends it (io->quality.reason set as the one-go fit
 * set it). */
static enum cal_reason work_fail(struct cal_plane_deck_work *w, enum cal_reason why)
{
    w->phase = CAL_DECK_PHASE_DONE;
    w->why = fail(w->io, why);
    return w->why;
}

/* The mean levelled vertical of m − h over the turn, Σ gᵀm/n − ḡᵀh (cal_plane_turn.h); the
 * fit's vertical is ≈ W33 times it (the couplings average out over a turn). */
static float turn_vertical_ut(const struct cal_plane_turn *turn, vec3f_t h_carrier_ut)
{
    return turn->mean_vert_ut - vec3f_dot(turn->mean_down_carrier, h_carrier_ut);
}

/* The start's vertical row from the dip rows. With the 2-D solution's horizontal rows and
 * hx, hy held, the dip block T·c(θ) is linear in x = (sd·W31, sd·W32, sd·W33, k3), k3 =
 * W₃·(c0 − h) (dip_coeffs): a 4-term least squares, and hz follows from k3. A tilted turn
 * whose vertical soft iron is far from 1, or whose hz is far from the roll's estimate,
 * otherwise spends its first Gauss–Newton folds (halved steps) getting there. Taken only
 * when this solve itself determines W33 and hz by the deck's own test (determined(), its
 * standard errors conditional on the held terms): a turn that barely tilts puts them far
 * off (round five: 29° of error at ±1.5°) and keeps the default start. F follows the new
 * W33 and hz (as the default start's follows its own); hold_decision puts the default F
 * back when the fit holds hz or W33 after all. Returns 1 when taken (t and F changed). */
static int dip_rows_start(struct cal_plane_deck_problem *p, float *t, const struct cal_plane_turn *turn,
                          float horiz0)
{
    enum { NC = 5 };
    static const unsigned char cols[4] = {6, 7, 8, 11};
    float c[N_DIP], b[N_DIP], tri[NC * (NC + 1) / 2] = {0}, row[NC];
    t[T_W31] = t[T_W32] = t[T_W33] = 0.0f;   /* W₃ = 0: c's x part is 0 */
    dip_coeffs(p, t, c, NULL);
    linalg_tri_mul(p->dip->r, N_DIP, c, b);
    const float *ri = p->dip->r;   /* row i of T from its diagonal */
    for (int i = 0; i < N_DIP; i++) {
        for (int k = 0; k < 4; k++) {
            row[k] = (i <= cols[k]) ? ri[cols[k] - i] : 0.0f;
        }
        row[4] = b[i];
        linalg_qr_add_row(tri, NC, row);
        ri += N_DIP - i;
    }
    /* R·x = −z; the residual's sum of squares is the last diagonal's square. */
    float x[4] = {0};
    for (int i = 3; i >= 0; i--) {
        float a = -tri[linalg_tri_index(NC, i, 4)];
        for (int k = i + 1; k < 4; k++) {
            a -= tri[linalg_tri_index(NC, i, k)] * x[k];
        }
        x[i] = a / tri[linalg_tri_index(NC, i, i)];
    }
    const float sigma = fabsf(tri[linalg_tri_index(NC, 4, 4)]) / sqrtf((float)(p->dip->h.count - 1 - 4));
    const float sd = p->dip->h.scale_ut;
    const float w31 = x[0] / sd, w32 = x[1] / sd, w33 = x[2] / sd;
    const vec3f_t d = vec3f_sub(p->dip->h.centre_ut, vec3f(p->s * t[T_HX], p->s * t[T_HY], 0.0f));
    const float dz_minus_hz = (x[3] - w31 * d.x - w32 * d.y) / w33;   /* c0z − hz */
    const float hz_ut = d.z - dz_minus_hz;
    /* Standard errors of W33 and hz: σ·‖R⁻ᵀ·∂/∂x‖ (forward substitution). */
    const float g[2][4] = {{0.0f, 0.0f, 1.0f / sd, 0.0f},
                           {d.x / (w33 * sd), d.y / (w33 * sd), dz_minus_hz / (w33 * sd), -1.0f / w33}};
    float se[2];
    for (int m = 0; m < 2; m++) {
        float u[4] = {0};
        for (int i = 0; i < 4; i++) {
            float a = g[m][i];
            for (int k = 0; k < i; k++) {
                a -= tri[linalg_tri_index(NC, k, i)] * u[k];
            }
            u[i] = a / tri[linalg_tri_index(NC, i, i)];
        }
        se[m] = sigma * sqrtf(sumsq(u, 4));
    }
    /* W33 within a factor of 2 of 1 (beyond that the 2-D start's horizontal rows are not
     * to be trusted either); W33's test at the old start's F (hold_decision's uses the F
     * in force then). */
    if (!(w33 > 0.5f && w33 < 2.0f && fabsf(hz_ut) < ELLIPSOID_MAX_SAMPLE_UT &&
          determined(se[0], p->field_ut, horiz0) && determined(se[1], 1.0f, horiz0))) {
        t[T_W33] = 1.0f;
        return 0;
    }
    t[T_W31] = w31;
    t[T_W32] = w32;
    t[T_W33] = w33;
    t[T_HZ] = hz_ut / p->s;
    const vec3f_t h_carrier_ut = vec3f(p->s * t[T_HX], p->s * t[T_HY], hz_ut);
    const float vz = w33 * turn_vertical_ut(turn, h_carrier_ut);
    p->field_ut = sqrtf(horiz0 * horiz0 + vz * vz);
    return 1;
}

/* The start: the 2-D solution; F from its horizontal field and the mean vertical; the
 * priors. Returns 0 on failure (work ended). */
static int start(struct cal_plane_deck_work *w)
{
    struct cal_result *io = w->io;
    const float horiz0 = io->quality.field_ut;
    /* hz from the roll when the turn gave one (a vertical hard iron of the field's size
     * otherwise costs Gauss–Newton several halved steps); the prior stays io's (a held hz:
     * hold_decision). */
    const float hz_start = (w->turn.hz_roll_ut != 0.0f) ? w->turn.hz_roll_ut : io->hard_iron_ut.z;
    const vec3f_t h_start_carrier_ut = vec3f(io->hard_iron_ut.x, io->hard_iron_ut.y, hz_start);
    const float vz = turn_vertical_ut(&w->turn, h_start_carrier_ut);
    w->horiz0 = horiz0;
    struct cal_plane_deck_problem *p = &w->p;
    p->along_path = w->tilt_max_deg >= CAL_DECK_PATH_MIN_TILT_DEG;
    p->field_ut = sqrtf(horiz0 * horiz0 + vz * vz);
    p->s = p->mag->scale_ut;
    if (!(p->field_ut > 1.0f) || !isfinite(p->field_ut)) {
        (void)work_fail(w, CAL_FAIL_NUMERICAL);
        return 0;
    }
    const mat3f_t *w0 = &io->soft_w;
    const float w12 = 0.5f * (w0->m[0][1] + w0->m[1][0]);
    const float t0[NP] = {w0->m[0][0], w12, w12, w0->m[1][1], 0.0f, 0.0f, 0.0f, 0.0f, 1.0f,
                          h_start_carrier_ut.x / p->s, h_start_carrier_ut.y / p->s, h_start_carrier_ut.z / p->s};
    memcpy(w->t, t0, sizeof w->t);
    for (int k = T_W13; k <= T_W33; k++) {
        p->prior[k] = (k == T_W33) ? 1.0f : 0.0f;
        p->prior_w[k] = 1.0f / PRIOR_SIGMA_W;
    }
    p->prior[T_HZ] = io->hard_iron_ut.z / p->s;
    p->prior_w[T_HZ] = 1.0f / PRIOR_SIGMA_HZ;
    p->rot_w = 1.0f / PRIOR_SIGMA_ROT;
    memcpy(w->weak_w, p->prior_w, sizeof w->weak_w);
    w->field_start_ut = p->field_ut;
    w->dip_start = dip_rows_start(p, w->t, &w->turn, horiz0);
    w->it = 0;
    w->half = 0;
    return 1;
}

enum cal_reason cal_plane_deck_begin(struct cal_plane_deck_work *w, const struct ellipsoid_acc *mag,
                                     const struct cal_rotation_acc *dip, const struct cal_plane_turn *turn,
                                     int hz_prior_known, float tilt_rms_deg, float tilt_max_deg,
                                     float max_residual_pct, float max_gap_deg, struct cal_result *io,
                                     struct cal_deck_info *info)
{
    memset(w, 0, sizeof *w);
    w->turn = *turn;
    w->tilt_max_deg = tilt_max_deg;
    w->max_residual_pct = max_residual_pct;
    w->max_gap_deg = max_gap_deg;
    w->io = io;
    w->info = info;
    w->p.mag = mag;
    w->p.dip = dip;
    w->phase = CAL_DECK_PHASE_DONE;
    w->why = CAL_OK;
    memset(info, 0, sizeof *info);
    info->hz_source = hz_prior_known ? CAL_DECK_HZ_EXPECTED : CAL_DECK_HZ_ZERO;
    info->tilt_rms_deg = tilt_rms_deg;
    info->tilt_max_deg = tilt_max_deg;
    info->hz_std_ut = INFINITY;
    info->dip_rms = NAN;
    info->heading_sigma_deg = NAN;
    if (mag->count < 2 * NP || dip->h.count < 2 * NP || turn->n < 2 * NP) {
        return work_fail(w, CAL_FAIL_TOO_FEW_POINTS);
    }
    if (!(tilt_rms_deg >= CAL_DECK_MIN_TILT_RMS_DEG)) {
        /* A level turn: nothing the tilt could determine (and without tilt, shrinking the
         * vertical row would satisfy "constant vertical component" trivially). */
        return CAL_OK;
    }
    info->used = 1;
    w->phase = CAL_DECK_PHASE_START;
    return CAL_OK;
}


/* D = E[b̂b̂ᵀ] over the turn (level frame ≈ carrier within the deck's tilts) on the row of
 * W that parameter k (a W term) is in: cos²dip/2 on the two horizontal rows, sin²dip on
 * the vertical one. */
static float noise_row_share(const struct cal_plane_deck_problem *p, int k)
{
    return (k >= T_W31) ? p->sin2_dip : 0.5f * (1.0f - p->sin2_dip);
}

/* σ² at θ from the magnitude rows' RMS rm there, rm²/Σᵢ Dᵢ|Wᵢ|²: the corrected field's
 * noise along b̂ (N below). */
static float noise_var_at(const struct cal_plane_deck_problem *p, const float *t, float rm)
{
    float tr_d = 0.0f;
    for (int k = T_W11; k <= T_W33; k++) {
        tr_d += noise_row_share(p, k) * t[k] * t[k];
    }
    return rm * rm / tr_d;
}

/* v = ½∇N at θ, N the field noise's expected share of the weighted sum (cal_plane_deck.h):
 * per sample σ²·|W₃|² in the dip rows and σ²·Σᵢ Dᵢ·|Wᵢ|² in the magnitude rows. Row i of W
 * gets (n·wm²·Dᵢ + [i = 3]·n·wd²)·σ²·Wᵢ, h nothing; σ² is the plain solution's
 * (noise_var). The noise and the weights stay fixed while the correction iterates:
 * re-estimated from the growing misfit, they would run away with it. Non-finite (no
 * noise known, or none at all): the step is refused, the plain solution stays. */
static void noise_gradient(const struct cal_plane_deck_problem *p, const float *t, float *v)
{
    const float km = (float)p->mag->count * p->wm * p->wm * p->noise_var;
    const float kd = (float)p->dip->h.count * p->wd * p->wd * p->noise_var;
    memset(v, 0, sizeof(float) * NP);
    for (int k = T_W11; k <= T_W33; k++) {
        v[k] = (km * noise_row_share(p, k) + ((k >= T_W31) ? kd : 0.0f)) * t[k];
    }
}

/* The DEBIAS run's σ² at the plain solution θ, fixed from then on. */
static void debias_noise(struct cal_plane_deck_problem *p, const float *t)
{
    float rm, rd;
    block_rms(p, t, &rm, &rd);
    p->noise_var = noise_var_at(p, t, rm);
    p->debias = 1;
}

/* Rᵀ·y = b in place, R the leading NP×NP triangle of tri (a zero pivot gives 0). */
static void tri_solve_transposed(const float *tri, float *b)
{
    const float *ri = tri;   /* row i from its diagonal */
    for (int i = 0; i < NP; ri += NCOL - i, i++) {
        const float *rk = tri;   /* column i down rows k < i: (k, i) is i − k past (k, k) */
        for (int k = 0; k < i; rk += NCOL - k, k++) {
            b[i] -= rk[i - k] * b[k];
        }
        const float d = ri[0];
        b[i] = (fabsf(d) > 1e-20f) ? b[i] / d : 0.0f;
    }
}

/* R·x = b in place, R the leading NP×NP triangle of tri (a zero pivot gives 0). */
static void tri_back_substitute(const float *tri, float *b)
{
    const float *ri = tri + linalg_tri_index(NCOL, NP - 1, NP - 1);   /* row i from its diagonal */
    for (int i = NP - 1; i >= 0; i--) {
        if (i < NP - 1) {
            ri -= NCOL - i;   /* row i is NCOL − i floats long */
        }
        for (int k = i + 1; k < NP; k++) {
            b[i] -= ri[k - i] * b[k];
        }
        const float d = ri[0];
        b[i] = (fabsf(d) > 1e-20f) ? b[i] / d : 0.0f;
    }
}

/* g −= w²·Jᵀ·r for one block (0: magnitude, 1: dip) at θ: the magnitude block's Jacobian is
 * R_e·∂v, so Jᵀr = ∂vᵀ·(R_eᵀ·r) (two triangle products, not twelve); the dip block's comes
 * after T from dip_coeffs. */
static void block_gradient(const struct cal_plane_deck_problem *p, const float *t, int dip, float *g)
{
    const int rows = dip ? N_DIP : N_MAG;
    const float *r = dip ? p->dip->r : p->mag->r;
    float c[N_DIP], j[NP][N_DIP], u[N_DIP] = {0};
    if (dip) {
        dip_coeffs(p, t, c, j);
    } else {
        mag_coeffs(p, t, c, j);
    }
    linalg_tri_mul(r, rows, c, c);   /* the block's residual */
    /* The weight the next iteration gives the block: a plain run's is taken at θ again
     * (as block_rms does), DEBIAS keeps its own. */
    float w2 = dip ? p->wd * p->wd : p->wm * p->wm;
    if (!p->debias) {
        const float rms = fmaxf(block_rms_of(p, dip, c), SIGMA_FLOOR_UT);
        w2 = 1.0f / (rms * rms);
    }
    if (dip) {
        memcpy(u, c, sizeof u);
    } else {
        const float *ri = r;   /* u = Rᵀ·c, row by row through the packed triangle */
        for (int i = 0; i < rows; i++) {
            for (int k = i; k < rows; k++) {
                u[k] += ri[k - i] * c[i];
            }
            ri += rows - i;
        }
    }
    for (int k = 0; k < NP; k++) {
        float s = 0.0f;
        for (int i = 0; i < rows; i++) {
            s += j[k][i] * u[i];
        }
        g[k] -= w2 * s;
    }
}

/* The size (standard errors) of the step the next iteration would take from θ, ‖q‖ with
 * q = R⁻ᵀ·(v − Jᵀr) (so R·δ = q), R the triangle of the step just taken (the Gauss–Newton
 * matrix one step old) and the gradient at θ with the weights the next iteration would
 * take: the rows' Jacobian and residual without their Givens fold. q into g. */
static float next_step_sigma(const struct cal_plane_deck_problem *p, const float *t, const float *tri, float *g)
{
    float row[NCOL];
    memset(g, 0, sizeof(float) * NP);
    block_gradient(p, t, 0, g);
    block_gradient(p, t, 1, g);
    for (int n = 0; n <= NP; n++) {
        if (prior_row(p, t, n, row)) {
            for (int k = 0; k < NP; k++) {
                g[k] -= row[k] * row[NP];
            }
        }
    }
    if (p->debias) {
        float v[NP];
        noise_gradient(p, t, v);
        for (int k = 0; k < NP; k++) {
            g[k] += v[k];
        }
    }
    tri_solve_transposed(tri, g);
    return sqrtf(sumsq(g, NP));
}

/* A straight step in h makes the dip block bilinear (W33 against hz): a noisy turn
 * started far from its solution along the weak direction (W33 −27 % on one) spent halved
 * steps there. */
void cal_plane_deck_step_apply(const struct cal_plane_deck_problem *p, const float *t, const float *delta, float *out)
{
    for (int k = 0; k < NP; k++) {
        out[k] = t[k] + delta[k];
    }
    if (!p->along_path) {
        return;   /* a turn that barely tilts */
    }
    if (p->prior_w[T_HX] >= HOLD_WEIGHT || p->prior_w[T_HY] >= HOLD_WEIGHT || p->prior_w[T_HZ] >= HOLD_WEIGHT) {
        return;   /* a held h term: its prior row is linear in the straight step */
    }
    mat3f_t w0, w1, w1_inv;
    vec3f_t h0, h1;
    unpack(p, t, &w0, &h0);
    unpack(p, out, &w1, &h1);
    if (!mat3f_inverse(&w1, &w1_inv, 1e-6f)) {
        return;
    }
    /* θ's h terms are carrier-frame hard iron in units of s. */
    const vec3f_t w_dh_carrier = mat3f_mul_vec(&w0, vec3f(delta[T_HX], delta[T_HY], delta[T_HZ]));
    const vec3f_t dh_carrier = mat3f_mul_vec(&w1_inv, w_dh_carrier);
    out[T_HX] = t[T_HX] + dh_carrier.x;
    out[T_HY] = t[T_HY] + dh_carrier.y;
    out[T_HZ] = t[T_HZ] + dh_carrier.z;
}

/* One Gauss–Newton iteration with the current priors (the loop body of the one-go run),
 * in two halves: the weights and the magnitude rows, then the dip and prior rows and the
 * step. The second returns 1 when the run goes on, 0 when it converged, -1 on a
 * non-finite step. */
static void gauss_newton_first_half(struct cal_plane_deck_problem *p, const float *t, float *tri)
{
    if (p->debias != 1) {   /* DEBIAS keeps the plain solution's weights and noise */
        float rm, rd;
        block_rms(p, t, &rm, &rd);
        p->wm = 1.0f / fmaxf(rm, SIGMA_FLOOR_UT);
        p->wd = 1.0f / fmaxf(rd, SIGMA_FLOOR_UT);
        if (p->debias) {   /* its first iteration: at the plain solution itself */
            debias_noise(p, t);
        }
    }
    build_mag(p, t, tri);
}

static int gauss_newton_step(struct cal_plane_deck_problem *p, float *t, const float *tri);

static int gauss_newton_second_half(struct cal_plane_deck_problem *p, float *t, float *tri)
{
    build_rest(p, t, tri);
    return gauss_newton_step(p, t, tri);
}

/* The step from the triangle of every row at θ (see gauss_newton_second_half). */
static int gauss_newton_step(struct cal_plane_deck_problem *p, float *t, const float *tri)
{
    /* DEBIAS: the noise's share out of the objective, Rᵀ·y = v (y 0 otherwise). */
    float y[NP] = {0};
    if (p->debias) {
        noise_gradient(p, t, y);
        tri_solve_transposed(tri, y);
    }
    /* R·δ = y − z (z: the residual column); ‖R·δ‖ is the step in standard errors. */
    float delta[NP];
    float step_sq = 0.0f;
    for (int i = NP - 1; i >= 0; i--) {
        delta[i] = y[i] - tri[linalg_tri_index(NCOL, i, NP)];
        step_sq += delta[i] * delta[i];
    }
    tri_back_substitute(tri, delta);
    float big = 0.0f;
    for (int i = NP - 1; i >= 0; i--) {
        if (!isfinite(delta[i])) {
            return -1;
        }
        big = fmaxf(big, fabsf(delta[i]));
    }
    int halved = 0;
    if (!p->debias) {
        /* A step that raises the cost (a turn the data barely determine: the quadric's
         * curvature takes Gauss–Newton far off) is halved until it does not. The cost at θ
         * is the folded residual column's. */
        float before = 0.0f, trial[NP];
        for (int i = 0; i <= NP; i++) {
            const float r = tri[linalg_tri_index(NCOL, i, NP)];
            before += r * r;
        }
        for (int n = 0; n < GN_HALVINGS; n++) {
            cal_plane_deck_step_apply(p, t, delta, trial);
            if (weighted_cost(p, trial) <= before + fmaxf(COST_SLACK, COST_SLACK_REL * before)) {
                break;
            }
            for (int k = 0; k < NP; k++) {
                delta[k] *= 0.5f;
            }
            halved = 1;
        }
    }
    float next[NP];
    cal_plane_deck_step_apply(p, t, delta, next);
    memcpy(t, next, sizeof next);
    if (p->debias) {
        if (!(p->debias_step0 > 0.0f)) {
            p->debias_step0 = big;
        }
        p->debias_step_prev = p->debias_step_last;
        p->debias_step_last = big;
    }
    /* Converged: the step is a small share of the parameters' own standard errors (‖R·δ‖,
     * the rows weighted by their residual RMS), or 1e-5 of the scale (far below the noise).
     * DEBIAS also when its step fell to 1e-3 of its first: float32 rounding keeps a
     * converged run's steps near 1e-5 (cal_plane_deck.h). */
    int converged = step_sq < STEP_SIGMA_SQ || big < 1e-5f ||
                    (p->debias && big < DEBIAS_CONTRACTION * p->debias_step0);
    /* A whole step of a few standard errors may have been the last: the step the next
     * iteration would take, measured without its fold, says so (and is taken). */
    if (!converged && !halved && step_sq < CHECK_SIGMA_SQ) {
        float q[NP];
        /* What taking it leaves: a run contracting by ‖q‖/‖R·δ‖ a step is then ‖q‖²/‖R·δ‖
         * from its solution (‖q‖ itself when it does not contract). */
        const float q_sigma = next_step_sigma(p, t, tri, q);
        converged = q_sigma * q_sigma < STEP_SIGMA * fmaxf(sqrtf(step_sq), q_sigma);
        if (converged) {
            tri_back_substitute(tri, q);   /* and that step is taken */
            cal_plane_deck_step_apply(p, t, q, next);
            memcpy(t, next, sizeof next);
        }
    }
    return converged ? 0 : 1;
}

/* What the data alone determine; hold the rest at the prior. Returns 1 when a second run
 * is needed. */
static int hold_decision(struct cal_plane_deck_work *w)
{
    struct cal_plane_deck_problem *p = &w->p;
    float *t = w->t;
    struct cal_deck_info *info = w->info;
    const float horiz0 = w->horiz0;
    float sd[NP];
    fold_block(p, t, 1, w->tri);
    float rot_sd_deg = std_errors_from(w->tri, sd, NULL);   /* data only: no priors */
    int hold = 0;
    if (isfinite(rot_sd_deg) && rot_sd_deg <= CAL_DECK_TERM_MAX_DEG && isfinite(sd[T_W12])) {
        info->rotation_fitted = 1;
    } else {
        p->rot_w = HOLD_WEIGHT;
        hold = 1;
    }
    info->hz_std_ut = sd[T_HZ] * p->s;
    if (!determined(sd[T_HZ], p->s, horiz0)) {
        p->prior_w[T_HZ] = HOLD_WEIGHT;
        if (info->hz_source == CAL_DECK_HZ_ZERO && w->turn.hz_roll_ut != 0.0f) {
            /* No field expected: held at the roll's estimate (the data's own,
             * cal_plane_turn.hz_roll_ut) rather than 0; the figure assumes its error as it
             * would 0's. The weak prior of the free run stays io's. */
            p->prior[T_HZ] = w->turn.hz_roll_ut / p->s;
            info->hz_source = CAL_DECK_HZ_ROLL;
        }
        hold = 1;
    } else {
        info->hz_source = CAL_DECK_HZ_FITTED;
    }
    for (int k = T_W13; k <= T_W33; k++) {
        if (determined(sd[k], p->field_ut, horiz0)) {
            info->couplings_fitted++;
        } else {
            p->prior_w[k] = HOLD_WEIGHT;
            hold = 1;
        }
    }
    if (w->dip_start && (p->prior_w[T_HZ] >= HOLD_WEIGHT || p->prior_w[T_W33] >= HOLD_WEIGHT)) {
        /* The old start's F, which matches the held values as it did before the dip-rows
         * start; W (its scale set by F) goes with it, so the free terms stay where the free
         * run put them. Defensive: no turn of 580 simulated ones and of a 90-turn sweep of
         * roll, dip and noise took this path. */
        const float k = w->field_start_ut / p->field_ut;
        for (int i = T_W11; i <= T_W33; i++) {
            t[i] *= k;
        }
        p->field_ut = w->field_start_ut;
    }
    if (hold) {
        /* From the prior again for the held terms (the free solve may have wandered). */
        for (int k = 0; k < NP; k++) {
            if (p->prior_w[k] >= HOLD_WEIGHT) {
                t[k] = p->prior[k];
            }
        }
        if (p->rot_w >= HOLD_WEIGHT) {
            t[T_W12] = t[T_W21] = 0.5f * (t[T_W12] + t[T_W21]);
        }
    }
    return hold;
}

/* The DEBIAS run starts from the plain solution, kept in t_ref. */
static void debias_begin(struct cal_plane_deck_work *w)
{
    struct cal_plane_deck_problem *p = &w->p;
    memcpy(w->t_ref, w->t, sizeof w->t_ref);
    const vec3f_t h = vec3f(p->s * w->t[T_HX], p->s * w->t[T_HY], p->s * w->t[T_HZ]);
    const float vert = w->t[T_W33] * turn_vertical_ut(&w->turn, h);
    p->sin2_dip = fminf(vert * vert / (p->field_ut * p->field_ut), 1.0f);
    p->debias = 2;   /* the weights and σ² at the plain solution, by the first iteration
                      * (the last plain iteration's were taken one step before it) */
    p->debias_step0 = 0.0f;
    p->debias_step_last = p->debias_step_prev = 0.0f;
    w->phase = CAL_DECK_PHASE_DEBIAS;
}

/* A correction's size against the plain solution. */
struct correction_size {
    float dw2, ww2, dh2;   /* |ΔW|², |W_plain|² (Frobenius), |Δh|² (µT²) */
};

/* noinline: three callers share one copy (128 B of flash). */
__attribute__((noinline)) static struct correction_size
correction_size(const mat3f_t *w_plain, vec3f_t h_plain, const mat3f_t *w_corr, vec3f_t h_corr)
{
    struct correction_size c = {0.0f, 0.0f, 0.0f};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            const float d = w_corr->m[i][j] - w_plain->m[i][j];
            c.dw2 += d * d;
            c.ww2 += w_plain->m[i][j] * w_plain->m[i][j];
        }
    }
    const vec3f_t dh = vec3f_sub(h_corr, h_plain);
    c.dh2 = vec3f_dot(dh, dh);
    return c;
}

/* W moved by at most rel of its size, h by that share of the field. */
static int correction_within(const struct correction_size *c, float rel, float field_ut)
{
    const float lim = rel * rel;
    return c->dw2 <= lim * c->ww2 && c->dh2 <= lim * field_ut * field_ut;
}

static int correction_small(const mat3f_t *w_plain, vec3f_t h_plain, const mat3f_t *w_corr, vec3f_t h_corr,
                            float field_ut)
{
    const struct correction_size c = correction_size(w_plain, h_plain, w_corr, h_corr);
    return correction_within(&c, CAL_DECK_DEBIAS_MAX_REL, field_ut);   /* the guard's limit */
}

int cal_plane_deck_refusal_known(const mat3f_t *w_plain, vec3f_t h_plain, const mat3f_t *w_corr, vec3f_t h_corr,
                                 float field_ut, float s, float last_step, float prev_step)
{
    if (!(prev_step > 0.0f && last_step >= 0.0f && last_step <= 0.5f * prev_step)) {
        return 0;
    }
    const float rho = last_step / prev_step;
    const float rest = 2.0f * last_step * rho / (1.0f - rho);   /* per term of θ */
    const struct correction_size c = correction_size(w_plain, h_plain, w_corr, h_corr);
    return sqrtf(c.dw2) - 3.0f * rest > CAL_DECK_DEBIAS_MAX_REL * sqrtf(c.ww2) ||
           sqrtf(c.dh2) - sqrtf(3.0f) * s * rest > CAL_DECK_DEBIAS_MAX_REL * field_ut;
}

int cal_plane_deck_debias_ok(const mat3f_t *w_plain, vec3f_t h_plain, const mat3f_t *w_corr, vec3f_t h_corr,
                             float field_ut, int converged)
{
    mat3f_t sym;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            sym.m[i][j] = 0.5f * (w_corr->m[i][j] + w_corr->m[j][i]);
        }
    }
    float emin, emax;
    struct onsite_params params;
    onsite_params_from_hard_soft(&params, w_corr, h_corr);
    return converged && correction_small(w_plain, h_plain, w_corr, h_corr, field_ut) &&
           ellipsoid_w_eig_range(&sym, &emin, &emax) == 0 && onsite_params_valid(&params);
}

/* The DEBIAS run at θ, against the plain solution in t_ref: the guard's answer known
 * (cal_plane_deck_refusal_known) ends the run; a refused correction only widens the
 * figure (shift_max_deg), and it has moved by little. Only on the turns that step along
 * the path, and when the first-order correction (t_first) was within twice the guard's
 * limit: a run that starts far off may contract for a step and still go further (a calm
 * deck's, 12.7 then 3.4 of θ), and then it refuses the turn (debias_guard); ending it
 * would hide that. */
static int debias_refusal_known(const struct cal_plane_deck_work *w)
{
    const struct cal_plane_deck_problem *p = &w->p;
    if (!p->along_path) {
        return 0;
    }
    mat3f_t w0, w1;
    vec3f_t h0, h1;
    unpack(p, w->t_ref, &w0, &h0);
    unpack(p, w->t_first, &w1, &h1);
    const struct correction_size first = correction_size(&w0, h0, &w1, h1);
    if (!correction_within(&first, 2.0f * CAL_DECK_DEBIAS_MAX_REL, p->field_ut)) {
        return 0;
    }
    unpack(p, w->t, &w1, &h1);
    return cal_plane_deck_refusal_known(&w0, h0, &w1, h1, p->field_ut, p->s, p->debias_step_last,
                                        p->debias_step_prev);
}

/* The plain solution back in θ; t_ref keeps the rejected one (the figure's shift). */
static void debias_refuse(struct cal_plane_deck_work *w)
{
    for (int k = 0; k < NP; k++) {
        const float c = w->t[k];
        w->t[k] = w->t_ref[k];
        w->t_ref[k] = c;
    }
}

/* The end of the DEBIAS run: the corrected θ stays when the guard accepts it; else the
 * plain solution comes back (debias_refuse). */
static void debias_guard(struct cal_plane_deck_work *w, int converged)
{
    struct cal_plane_deck_problem *p = &w->p;
    p->debias = 0;
    mat3f_t w0, w1;
    vec3f_t h0, h1;
    unpack(p, w->t_ref, &w0, &h0);
    unpack(p, w->t, &w1, &h1);
    if (cal_plane_deck_debias_ok(&w0, h0, &w1, h1, p->field_ut, converged)) {
        w->info->debiased = 1;
        return;
    }
    debias_refuse(w);
    if (!converged && !correction_small(&w0, h0, &w1, h1, p->field_ut)) {
        /* A run that went far off without converging says nothing of the bias (its shift
         * reached 178° on a turn 0.8° off); its first step, the first-order correction,
         * does — unless that is far off too: then the bias is not known
         * (cal_plane_deck_finish refuses). A large correction that converged stays the
         * shift's alternative: on calm decks it is the better-placed one. */
        memcpy(w->t_ref, w->t_first, sizeof w->t_ref);
        unpack(p, w->t_ref, &w1, &h1);
        w->info->bias_unknown = !correction_small(&w0, h0, &w1, h1, p->field_ut);
    }
}

/* 1 when a prior holds a term that is not determined (hold_decision). */
static int any_held(const struct cal_plane_deck_problem *p)
{
    for (int k = 0; k < NP; k++) {
        if (p->prior_w[k] >= HOLD_WEIGHT) {
            return 1;
        }
    }
    return 0;
}

/* After a step of the current run: it goes on, or it ends and the next stage begins.
 * Returns 1 while more calls are needed. */
static int run_continue(struct cal_plane_deck_work *w, int more)
{
    const int debias = (w->phase == CAL_DECK_PHASE_DEBIAS);
    if (more < 0 && !debias) {
        (void)work_fail(w, CAL_FAIL_NUMERICAL);
        return 0;
    }
    w->it++;
    if (debias && w->it == 1) {
        memcpy(w->t_first, w->t, sizeof w->t_first);   /* θ + C·v: the first-order correction */
    }
    if (more > 0 && debias && w->it < GN_ITER && debias_refusal_known(w)) {   /* not a run out of iterations */
        more = 0;
    }
    if (more > 0 && w->it < GN_ITER) {
        return 1;
    }
    w->it = 0;
    if (debias) {
        debias_guard(w, more == 0);
        /* Kept, with no term held: its last triangle is the prediction's (the same
         * weights and weak priors, at most its last steps away: ≤ 10 σ). */
        w->tri_ready = w->info->debiased && !any_held(&w->p);
        w->phase = CAL_DECK_PHASE_FINISH;
        return 0;
    }
    if (w->phase == CAL_DECK_PHASE_FIRST_RUN) {
        w->phase = CAL_DECK_PHASE_HOLD;
    } else {
        debias_begin(w);
    }
    return 1;
}

/* The iterating stages are noinline: with LTO their frames would otherwise join the solve
 * job's step frame, which is on the stack under every other mode's stages too. */
__attribute__((noinline)) int cal_plane_deck_iterate(struct cal_plane_deck_work *w)
{
    switch (w->phase) {
    case CAL_DECK_PHASE_START:
        w->phase = start(w) ? CAL_DECK_PHASE_FIRST_RUN : CAL_DECK_PHASE_DONE;
        return w->phase != CAL_DECK_PHASE_DONE;
    case CAL_DECK_PHASE_FIRST_RUN:
    case CAL_DECK_PHASE_SECOND_RUN:
    case CAL_DECK_PHASE_DEBIAS:
        if (!w->half) {
            gauss_newton_first_half(&w->p, w->t, w->tri);
            w->half = 1;
            return 1;
        }
        w->half = 0;
        return run_continue(w, gauss_newton_second_half(&w->p, w->t, w->tri));
    case CAL_DECK_PHASE_HOLD:
        if (!w->half) {
            /* The weights at θ, as the next run's first iteration takes them. */
            gauss_newton_first_half(&w->p, w->t, w->tri);
            w->half = 1;
            return 1;
        }
        w->half = 0;
        if (hold_decision(w)) {
            w->phase = CAL_DECK_PHASE_SECOND_RUN;   /* from the held θ: its own rows */
            return 1;
        }
        /* Nothing held: θ, the weights and the data rows are the DEBIAS run's first
         * iteration's; its noise, the priors and the step complete it. */
        debias_begin(w);
        debias_noise(&w->p, w->t);
        add_priors(&w->p, w->t, w->tri);
        return run_continue(w, gauss_newton_step(&w->p, w->t, w->tri));
    default:
        return 0;
    }
}

/* FINISH's limits on θ (unpacked into w->w, w->h): the dip residual (ACCELERATION: the
 * tilt is unusable), then the turn through the correction — scale, residual
 * (RESIDUAL_TOO_LARGE). pj is filled when the dip passes. */
static enum cal_reason judge_limits(struct cal_plane_deck_work *w, float *dip_rms, struct points_judgement *pj)
{
    struct cal_plane_deck_problem *p = &w->p;
    unpack(p, w->t, &w->w, &w->h);
    float rm, rd;
    block_rms(p, w->t, &rm, &rd);
    *dip_rms = rd / p->field_ut;
    if (!(*dip_rms <= CAL_DECK_MAX_DIP_RMS)) {
        return CAL_FAIL_ACCELERATION;
    }
    judge_turn(p, &w->w, w->h, w->horiz0, rm, rd, pj);
    return (100.0f * pj->residual_rms_ut / pj->horiz_ut <= w->max_residual_pct) ? CAL_OK
                                                                              : CAL_FAIL_RESIDUAL_TOO_LARGE;
}

enum cal_reason cal_plane_deck_finish(struct cal_plane_deck_work *w)
{
    if (w->phase != CAL_DECK_PHASE_FINISH) {
        return w->why;   /* a level turn (CAL_OK, io unchanged) or a failure */
    }
    struct cal_plane_deck_problem *p = &w->p;
    struct cal_result *io = w->io;
    struct cal_deck_info *info = w->info;
    float dip_rms;
    struct points_judgement pj;
    enum cal_reason why = judge_limits(w, &dip_rms, &pj);
    if (why != CAL_OK && info->debiased) {
        /* A correction these limits refuse: the plain solution back, not a refused turn. */
        info->debiased = 0;
        w->tri_ready = 0;
        debias_refuse(w);
        why = judge_limits(w, &dip_rms, &pj);
    }
    info->dip_rms = dip_rms;
    if (why == CAL_FAIL_ACCELERATION) {
        return work_fail(w, why);   /* the tilt is unusable */
    }
    w->horiz = pj.horiz_ut;
    w->vert = pj.vert_ut;
    w->horiz_fit = w->horiz / pj.scale;   /* at the scale of θ */
    w->vert_fit = w->vert / pj.scale;
    struct cal_quality *q = &io->quality;
    q->residual_rms_ut = pj.residual_rms_ut;
    q->residual_pct = 100.0f * q->residual_rms_ut / w->horiz;
    if (why != CAL_OK) {
        return work_fail(w, why);
    }
    if (info->bias_unknown) {
        return work_fail(w, CAL_FAIL_NUMERICAL);   /* no figure could be had (debias_guard) */
    }
    q->coverage_pct = w->turn.coverage_pct;
    if (!(w->turn.gap_deg <= w->max_gap_deg)) {
        return work_fail(w, CAL_FAIL_POOR_COVERAGE);
    }
    struct onsite_params params;   /* made again at the end (the same call on the same w, h) */
    onsite_params_from_hard_soft(&params, &w->w, w->h);
    if (!onsite_params_valid(&params)) {
        return work_fail(w, CAL_FAIL_NUMERICAL);
    }
    /* Covariance for the prediction: the weak priors only, so a held term carries the
     * uncertainty of its prior into the tilted attitudes. */
    memcpy(p->prior_w, w->weak_w, sizeof w->weak_w);
    p->rot_w = info->rotation_fitted ? 1.0f / PRIOR_SIGMA_ROT : HOLD_WEIGHT;   /* held: reported apart */
    w->tilt_eval = fminf(fmaxf(w->tilt_max_deg, 0.0f), CAL_DECK_TILT_LIMIT_DEG);
    w->phase = CAL_DECK_PHASE_PREDICT_BEGIN;
    return CAL_OK;
}

__attribute__((noinline)) int cal_plane_deck_predict_begin(struct cal_plane_deck_work *w)
{
    if (w->phase != CAL_DECK_PHASE_PREDICT_BEGIN) {
        return 0;
    }
    if (!w->tri_ready) {
        if (!w->half) {
            build_mag(&w->p, w->t, w->tri);
            w->half = 1;
            return 1;
        }
        w->half = 0;
        build_rest(&w->p, w->t, w->tri);
    }
    float sd[NP];
    (void)std_errors_from(w->tri, sd, w->cov);   /* cov over the triangle (read first) */
    mat3f_t wt;
    vec3f_t h;
    unpack(&w->p, w->t, &wt, &h);
    w->ss = 0.0f;
    w->shift_max_deg = 0.0f;
    w->hz_assumed_max_deg = 0.0f;
    /* hz held without an expected field: its assumed error, in θ's units (cal_plane_deck.h). */
    w->hz_assumed_sigma = (w->info->used && (w->info->hz_source == CAL_DECK_HZ_ZERO ||
                                             w->info->hz_source == CAL_DECK_HZ_ROLL))
                              ? cal_deck_hz_assumed_ut(h) / w->p.s
                              : 0.0f;
    w->count = 0;
    w->attitude = 0;
    /* W⁻¹ after the covariance: it shares the triangle's memory, now read. */
    w->phase = mat3f_inverse(&wt, &w->winv, 1e-6f) ? CAL_DECK_PHASE_PREDICT : CAL_DECK_PHASE_PREDICTED;
    w->sigma_deg = NAN;
    return 0;
}

void cal_plane_deck_heading_gradient(const struct cal_plane_deck_problem *p, const float *theta,
                                     const mat3f_t *c_carrier_to_ned, vec3f_t mag_carrier_ut, float horiz_ut,
                                     float *grad)
{
    mat3f_t w;
    vec3f_t h;
    unpack(p, theta, &w, &h);
    /* ∂ψ/∂b: a small δb turns the field's horizontal part by its east component over H,
     * and the heading the other way. */
    const float k = -DEG_PER_RAD / horiz_ut;
    const float c[3] = {k * c_carrier_to_ned->m[1][0], k * c_carrier_to_ned->m[1][1],
                        k * c_carrier_to_ned->m[1][2]};
    const vec3f_t d = vec3f_sub(mag_carrier_ut, h);
    const float dv[3] = {d.x, d.y, d.z};
    /* δb = δW·(m − h) − W·δh. */
    for (int n = 0; n <= T_W33; n++) {
        grad[n] = c[W_ROW[n]] * dv[W_COL[n]];
    }
    for (int col = 0; col < 3; col++) {
        grad[T_HX + col] = -p->s * (c[0] * w.m[0][col] + c[1] * w.m[1][col] + c[2] * w.m[2][col]);
    }
}

/* hz held without an expected field (cal_plane_deck.h): its error is not the data's
 * standard error, so the term leaves the covariance's share: var becomes the
 * variance given hz, and hz's whole effect, the total derivative gᵀC·e_z / C_zz (hz's own
 * and the other terms' regression on it), times the assumed size sigma, goes to the
 * assumed part's largest. cov: the packed covariance; grad: the heading gradient (deg). */
static void held_hz_split(const float *cov, const float *grad, float sigma, float *var, float *assumed_max_deg)
{
    _Static_assert(T_HZ == NP - 1, "hz is the last parameter: its column is (i, T_HZ), i <= T_HZ");
    float gc = 0.0f;
    for (int i = 0; i < NP; i++) {
        gc += grad[i] * cov[linalg_tri_index(NP, i, T_HZ)];
    }
    const float czz = cov[linalg_tri_index(NP, T_HZ, T_HZ)];
    if (!(czz > 0.0f)) {
        return;   /* no covariance for hz: the marginal var stays */
    }
    *var -= gc * gc / czz;
    const float effect = fabsf(gc / czz) * sigma;
    if (isfinite(effect)) {
        *assumed_max_deg = fmaxf(*assumed_max_deg, effect);
    }
}

float cal_deck_hz_assumed_ut(vec3f_t h_carrier_ut)
{
    const float per_axis = sqrtf(0.5f * (h_carrier_ut.x * h_carrier_ut.x + h_carrier_ut.y * h_carrier_ut.y));
    return isfinite(per_axis) ? fmaxf(per_axis, CAL_DECK_HZ_ASSUMED_MIN_UT) : CAL_DECK_HZ_ASSUMED_MIN_UT;
}

/* One test attitude of heading_sigma_deg: set = index / 12 (level, roll, pitch by the
 * tilt), heading (index % 12)·30°. */
static void predict_attitude(struct cal_plane_deck_work *w, int index)
{
    const struct cal_plane_deck_problem *p = &w->p;
    const float *t = w->t;
    vec3f_t h = vec3f(p->s * t[T_HX], p->s * t[T_HY], p->s * t[T_HZ]);
    const int set = index / 12, k = index % 12;
    float th = (set == 2) ? w->tilt_eval * RAD_PER_DEG : 0.0f;
    float ph = (set == 1) ? w->tilt_eval * RAD_PER_DEG : 0.0f;
    mat3f_t rnc = carrier_to_ned((float)k * 30.0f * RAD_PER_DEG, th, ph);
    vec3f_t b = mat3f_tmul_vec(&rnc, vec3f(w->horiz_fit, 0.0f, w->vert_fit));
    vec3f_t m = vec3f_add(mat3f_mul_vec(&w->winv, b), h);
    float grad[NP];
    cal_plane_deck_heading_gradient(p, t, &rnc, m, w->horiz_fit, grad);
    /* gradᵀ·cov·grad on the packed upper triangle: the diagonal, and each pair i < j twice. */
    float var = 0.0f;
    const float *c = w->cov;
    for (int i = 0; i < NP; i++) {
        float row = 0.5f * c[0] * grad[i];
        for (int j = i + 1; j < NP; j++) {
            row += c[j - i] * grad[j];
        }
        var += 2.0f * grad[i] * row;
        c += NP - i;
    }
    if (w->hz_assumed_sigma > 0.0f) {
        held_hz_split(w->cov, grad, w->hz_assumed_sigma, &var, &w->hz_assumed_max_deg);
    }
    w->ss += fmaxf(var, 0.0f);
    w->count++;
    /* The systematic part: the other solution of the bias correction (cal_plane_deck.h).
     * θ turns m into b, north in NED; the other solution's field, in NED, points the
     * heading difference west of north (the attitude is the test attitude's). */
    mat3f_t w_ref;
    vec3f_t h_ref_carrier_ut;
    unpack(p, w->t_ref, &w_ref, &h_ref_carrier_ut);
    const vec3f_t b_ref_carrier_ut = mat3f_mul_vec(&w_ref, vec3f_sub(m, h_ref_carrier_ut));
    const vec3f_t b_ref_ned_ut = mat3f_mul_vec(&rnc, b_ref_carrier_ut);
    const float shift = fabsf(atan2f(b_ref_ned_ut.y, b_ref_ned_ut.x)) * DEG_PER_RAD;
    if (isfinite(shift)) {
        w->shift_max_deg = fmaxf(w->shift_max_deg, shift);
    }
}

__attribute__((noinline)) int cal_plane_deck_predict(struct cal_plane_deck_work *w, int attitudes)
{
    if (w->phase != CAL_DECK_PHASE_PREDICT) {
        return 0;
    }
    for (int i = 0; i < attitudes && w->attitude < CAL_DECK_PREDICT_ATTITUDES; i++) {
        predict_attitude(w, w->attitude++);
    }
    if (w->attitude < CAL_DECK_PREDICT_ATTITUDES) {
        return 1;
    }
    /* The systematic shift in quadrature with the max figure (cal_plane_deck.h): the whole
     * bias when the correction was not applied, nothing when it was. */
    const float shift_1sigma = w->info->debiased ? 0.0f : w->shift_max_deg / CAL_PLANE_DECK_MAX_FACTOR;
    w->sigma_deg = sqrtf(w->ss / (float)w->count + shift_1sigma * shift_1sigma);
    w->phase = CAL_DECK_PHASE_PREDICTED;
    return 0;
}

enum cal_reason cal_plane_deck_end(struct cal_plane_deck_work *w)
{
    if (w->phase != CAL_DECK_PHASE_PREDICTED) {
        return w->why;
    }
    struct cal_result *io = w->io;
    struct cal_quality *q = &io->quality;
    w->info->heading_sigma_deg = w->sigma_deg;
    w->info->shift_deg = w->shift_max_deg;
    w->info->hz_assumed_deg = w->hz_assumed_max_deg;
    onsite_params_from_hard_soft(&io->params, &w->w, w->h);
    io->soft_w = w->w;
    io->hard_iron_ut = w->h;
    q->field_ut = w->horiz;
    q->dip_deg = atan2f(w->vert, w->horiz) * DEG_PER_RAD;
    q->heading_error_deg = w->info->heading_sigma_deg;
    q->reason = CAL_OK;
    w->phase = CAL_DECK_PHASE_DONE;
    return CAL_OK;
}

enum cal_reason cal_plane_deck_refine(const struct ellipsoid_acc *mag, const struct cal_rotation_acc *dip,
                                      const struct cal_plane_turn *turn, int hz_prior_known,
                                      float tilt_rms_deg, float tilt_max_deg, float max_residual_pct,
                                      float max_gap_deg, struct cal_result *io, struct cal_deck_info *info)
{
    struct cal_plane_deck_work w;
    enum cal_reason why = cal_plane_deck_begin(&w, mag, dip, turn, hz_prior_known, tilt_rms_deg,
                                               tilt_max_deg, max_residual_pct, max_gap_deg, io, info);
    if (why != CAL_OK) {
        return why;
    }
    while (cal_plane_deck_iterate(&w)) {
    }
    why = cal_plane_deck_finish(&w);
    if (why != CAL_OK) {
        return why;
    }
    while (cal_plane_deck_predict_begin(&w)) {
    }
    while (cal_plane_deck_predict(&w, CAL_DECK_PREDICT_ATTITUDES)) {
    }
    return cal_plane_deck_end(&w);
}

void cal_deck_hz_est_init(struct cal_deck_hz_est *e)
{
    memset(e, 0, sizeof *e);
}

void cal_deck_hz_est_add(struct cal_deck_hz_est *e, float px, float py, float tx, float ty)
{
    if (!isfinite(px) || !isfinite(py) || !isfinite(tx) || !isfinite(ty)) {
        return;
    }
    if (e->n > 0) {
        float dtx = tx - e->last_tx, dty = ty - e->last_ty;
        e->sum_pt += (px - e->last_px) * dtx + (py - e->last_py) * dty;
        e->sum_tt += dtx * dtx + dty * dty;
    }
    e->last_px = px;
    e->last_py = py;
    e->last_tx = tx;
    e->last_ty = ty;
    e->n++;
}

float cal_deck_hz_est_ut(const struct cal_deck_hz_est *e)
{
    if (!(e->sum_tt >= CAL_DECK_HZ_EST_MIN_TT)) {
        return 0.0f;
    }
    float hz = e->sum_pt / e->sum_tt;
    return (isfinite(hz) && fabsf(hz) < ELLIPSOID_MAX_SAMPLE_UT) ? hz : 0.0f;
}
