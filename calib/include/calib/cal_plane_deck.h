/*
 * cal_plane_deck.h — PLANE_CIRCLE on a rolling deck: the measured attitude in the plane fit.
 *
 * A level turn sees the field only through the carrier's horizontal plane, so the vertical
 * hard iron hz and the soft-iron terms that couple the vertical axis (W13, W23, W31, W32,
 * W33) stay unknown, and at a tilt τ they leak into the heading as ~ τ·hz/H. When the deck
 * rolls and pitches during the turn, the accelerometer says where the vertical is at every
 * sample, and two conditions on the corrected field b = W·(m − h) (carrier frame) pin
 * these terms down:
 *   - constant magnitude, |b|² = F²: an algebraic residual that is a quadric in m, so its
 *     sum of squares over every sample is ‖R_e·v(W, h)‖² with R_e the ellipsoid moments
 *     (ellipsoid_fit.h, 10 terms, O(1));
 *   - constant vertical component, gᵀ·b = V (constant dip): linear in the products g⊗m and
 *     g, so its centred sum of squares is ‖T·w(W, h)‖² with T the rotation-step moments
 *     (cal_rotation_acc.h, 12 terms, O(1); V is eliminated by the centring).
 * Unknowns (12): the horizontal block W11, W12, W21, W22, the vertical couplings W13, W23,
 * W31, W32, W33, and h (3). F is fixed (it only sets the scale). A rotation about the
 * vertical, (W12 − W21)/2, leaves both conditions unchanged at level (a level turn cannot
 * see it); on a tilted deck the vertical component sees it to first order in the tilt, so
 * it is fitted when determined, and held at 0 (W12 = W21) otherwise — the plane modes'
 * reported figure then carries it (cal_plane_predict.h).
 * Gauss–Newton from the 2-D solution, each block weighted by its own residual RMS, a weak
 * prior on the vertical terms; every step is a Givens QR of the rows (no normal equations),
 * the Jacobian analytic (R·∂c/∂θ). The vertical row W₃ and hz start from the dip rows
 * alone (a 4-term least squares with the horizontal rows held) when those determine W33
 * and hz; otherwise W₃ = (0, 0, 1) and hz from the roll's estimate when the turn gave one
 * (cal_plane_turn.hz_roll_ut; the free run's prior stays io's, and an hz held without
 * an expected field is held at that estimate). A run stops when its step was
 * within 0.25 of the parameters' standard errors, or, after a step under 10 σ, the next
 * one would be (measured from the gradient at θ, with the weights the next iteration would
 * take, and the step's own triangle, without a fold; that step is then taken); a plain
 * run's step that raises the weighted cost is halved.
 *
 * Observability: a term is "determined" when the data alone (without the prior) fix it
 * well enough that its error would move the heading at CAL_DECK_EVAL_TILT_DEG of tilt by
 * less than CAL_DECK_TERM_MAX_DEG. Terms that are not determined are held at their prior
 * (hz: the value from the expected vertical field, else the roll's estimate, else 0;
 * couplings: 0, W33 = 1) and the solve is repeated; the result says which were fitted.
 * (The rotation's test is its own standard error, the heading offset it would leave,
 * against CAL_DECK_TERM_MAX_DEG.)
 *
 * Frames: carrier frame in and out (as cal_plane.h).
 */
#ifndef CALIB_CAL_PLANE_DECK_H
#define CALIB_CAL_PLANE_DECK_H

#include "calib/cal_plane_turn.h"
#include "calib/cal_rotation_acc.h"
#include "calib/cal_space.h"
#include "calib/ellipsoid_fit.h"
#include "calib/vec3.h"

/* The model's tilt limit on a deck: beyond it the small-tilt assumptions of the 2-D start
 * and of the circle tracker no longer hold. */
#define CAL_DECK_TILT_LIMIT_DEG 15.0f
/* A turn whose RMS tilt is below this is a level turn: the 2-D fit alone is used. */
#define CAL_DECK_MIN_TILT_RMS_DEG 1.0f
/* Observability test of a term: its heading effect at this tilt... */
#define CAL_DECK_EVAL_TILT_DEG 10.0f
/* ... from its data-only standard error must stay below this. Loose on purpose: a term
 * held at its prior leaves whatever the installation has (up to degrees for the rotation),
 * a fitted one its standard error, which the reported figure carries. */
#define CAL_DECK_TERM_MAX_DEG 0.25f
/* Linear acceleration: RMS of the dip residual (fraction of the field, ≈ rad of tilt)
 * above this makes the attitude unusable (≈ 10-15 mg RMS across gravity, tilt errors of
 * ~0.7°; a clean deck turn leaves ~0.001, sensor noise of 200 nT ~0.004). */
#define CAL_DECK_MAX_DIP_RMS 0.01f
#define CAL_DECK_PARAMS 12

/* While a rolling turn is collected, the vertical hard iron tilts into the levelled
 * horizontal field: p = p_true + hz·t, with t the levelled horizontal part of the carrier's
 * z axis. The roll changes t much faster than the turn changes p_true, so the sample-to-
 * sample changes give hz by regression, Σ Δp·Δt / Σ |Δt|², and the circle tracker and the
 * 2-D start follow p − hz·t instead of a trace the roll smears by hz·sin τ. O(1). */
struct cal_deck_hz_est {
    float last_px, last_py, last_tx, last_ty;
    float sum_pt, sum_tt;
    int n;
};
/* Σ |Δt|² (rad²) before the estimate is used: about 2 s of a ±10° roll at 0.15 Hz, three
 * times what accelerometer noise gives a level turn in a minute. */
#define CAL_DECK_HZ_EST_MIN_TT 2e-4f

void cal_deck_hz_est_init(struct cal_deck_hz_est *e);
/* One sample: levelled horizontal field (px, py) µT and of the carrier z axis (tx, ty). */
void cal_deck_hz_est_add(struct cal_deck_hz_est *e, float px, float py, float tx, float ty);
/* The running hz (µT); 0 until enough tilt change was seen. */
float cal_deck_hz_est_ut(const struct cal_deck_hz_est *e);

/* Where hz came from. */
enum cal_deck_hz {
    CAL_DECK_HZ_ZERO = 0,      /* not determined, no expected field: 0 */
    CAL_DECK_HZ_EXPECTED = 1,  /* not determined: from the expected vertical field */
    CAL_DECK_HZ_FITTED = 2,    /* determined by the tilts of the turn */
    CAL_DECK_HZ_ROLL = 3,      /* not determined, no expected field: the roll's estimate
                                * (cal_deck_hz_est, the turn's hz_roll_ut) */
};

struct cal_deck_info {
    int used;                 /* 1: the attitude-aware fit ran (turn tilted enough) */
    enum cal_deck_hz hz_source;
    int couplings_fitted;     /* how many of W13, W23, W31, W32, W33 were determined (0-5) */
    int rotation_fitted;      /* 1: the rotation about the vertical was determined */
    float hz_std_ut;          /* data-only standard error of hz */
    float tilt_rms_deg;       /* RMS tilt of the turn */
    float tilt_max_deg;       /* largest tilt of the turn */
    float dip_rms;            /* RMS dip residual / field after the fit */
    float heading_sigma_deg;  /* 1-σ RMS heading error from the covariance, level and tilted,
                               * with the systematic shift (below) */
    float shift_deg;          /* largest heading shift between the plain least-squares
                               * and the bias-corrected solution over the test attitudes */
    int debiased;             /* 1: the noise bias was removed (below); 0: the plain
                               * least-squares solution (the correction failed a guard) */
    float hz_assumed_deg;     /* hz held without an expected field (ZERO, ROLL): the largest
                               * heading error its assumed error leaves over the test
                               * attitudes (below); 0 otherwise */
    int bias_unknown;         /* 1: the noise bias could not be bounded (the bias correction
                               * and its first step both far off: the tilts barely see the
                               * vertical terms); the turn is refused NUMERICAL unless a
                               * limit checked before refused it */
};
/* hz held without an expected field (the tilts too small to determine it): at the roll's
 * running estimate when the turn gave one (CAL_DECK_HZ_ROLL), else at 0 (ZERO). Either
 * way its error is not measured by the fit: 0 is off by the installation's whole hz, and
 * the roll's estimate, a sample-to-sample regression on small tilt changes, by 4 µT
 * (median) on ±2.5° turns, with outliers beyond 40 µT. The figure assumes an error of the
 * size of the horizontal hard iron per axis the turn did measure, √((hx² + hy²)/2), at
 * least CAL_DECK_HZ_ASSUMED_MIN_UT. Its heading effect is reported as the figure's
 * assumed part, like the level turn's rotation (cal_plane_predict.h): the linear response
 * of the prediction's covariance to hz (the other terms' regression on it, with the weak
 * priors of the prediction and F fixed at the start's value; a model of how the held
 * value moves them, not a re-solve: on simulated calm decks held at 0 the error is 1.2×
 * that response times the true hz, median of 50 turns); the covariance then keeps only
 * the terms' variance given hz. */
#define CAL_DECK_HZ_ASSUMED_MIN_UT 5.0f
/* The assumed error (µT) of a held hz without an expected field, from the fitted h (carrier). */
float cal_deck_hz_assumed_ut(vec3f_t h_carrier_ut);
/* The errors-in-variables bias, and its removal. The field noise enters both blocks'
 * residuals through W: the dip rows' gᵀ·W·(m − h) through the vertical row W₃ (variance
 * σ²·|W₃|²), the magnitude rows' through b̂ᵀ·W (σ²·b̂ᵀWWᵀb̂, mostly W₃ again at high dip). So
 * the plain sum of squares rewards a smaller W₃ (least squares with noise in the
 * regressors), along the direction only the tilts determine (the fit's vertical against
 * its horizontal scale, with hz). The bias is ∝ σ², and at a tilt τ the vertical-scale
 * error k it leaves moves the heading by ≈ k·tan(dip)·sin τ (2.6-2.8° at 70° of dip and
 * 200 nT). It is removed in the sense of adjusted least squares: the noise's expected share
 * N(θ) of the weighted sum is taken out of the objective, whose stationary point solves
 * Jᵀr = ½∇N = v. After the plain Gauss–Newton runs, a third run (DEBIAS) steps
 * R·δ = −Qᵀr + R⁻ᵀ·v on the same triangle (one more triangular solve), with the weights,
 * σ² and the dip fixed at the plain solution; its first step is the first-order correction
 * θ + C·v. Held terms stay held. Guard (cal_plane_deck_debias_ok): the run converged within
 * a plain run's 8 iterations — by the plain runs' tests, or its step fell to 1e-3 of its
 * first, or below 1e-5
 * (float32 rounding keeps the steps of a well-determined run wandering at 1e-5..6e-5, so
 * an absolute test alone refused good corrections by chance); a correction the data
 * barely determine contracts too slowly for that — the correction is small, the corrected
 * W's symmetric part is positive definite and the parameters are valid; then, in FINISH,
 * the corrected solution must also pass the dip and residual limits. Otherwise the plain
 * solution stays (info->debiased = 0).
 * The figure's systematic part: s, the largest heading difference between the plain and
 * the corrected solution over the test attitudes (a refused correction that neither
 * converged nor stayed small, a run gone far off, is replaced there by the run's first
 * step, θ + C·v; when that is not small either, the bias is not known and the turn is
 * refused NUMERICAL: the tilts were too weak for the fit, and any figure would be a
 * guess). Not applied, the whole bias s is a systematic shift, in quadrature with the max
 * figure: the 1-σ figure becomes
 * √(σ² + (s / CAL_PLANE_DECK_MAX_FACTOR)²). Applied, nothing is left of it to first order,
 * and no term is added (a quarter of s put more cases over-predicted than it covered). */
#define CAL_DECK_DEBIAS_MAX_REL 0.25f

/* Refine a PLANE_CIRCLE result (io: from cal_plane_circle_solve with the deck's tilt limit,
 * carrier frame, W = [[W2, 0], [0, 1]], h = (h2, hz prior)) with the attitude of every
 * sample. mag: ellipsoid moments of every used sample (carrier frame); dip: the
 * rotation-step moments of the same samples (carrier frame, gated |a|); turn: the turn's
 * heading gap and coverage and its mean vertical (cal_plane_turn.h; no points: the
 * horizontal field, vertical and residual after the fit come from the moments).
 * hz_prior_known: io's hz comes from the
 * expected field. tilt_rms_deg / tilt_max_deg: the turn's tilt. max_residual_pct: the
 * residual limit (of the field). Returns CAL_OK (io updated, info filled), ACCELERATION
 * (the dip residual says the attitude is disturbed by linear acceleration), RESIDUAL_TOO_LARGE,
 * POOR_COVERAGE (gap above max_gap_deg), NUMERICAL, TOO_FEW_POINTS. On failure io keeps
 * its parameters and io->quality.reason is set. A turn with tilt_rms_deg below
 * CAL_DECK_MIN_TILT_RMS_DEG returns CAL_OK with io unchanged and info->used = 0.
 * Stack: the work (812 B on ARM) and one stage's frames; O(iterations · 12²·29). */
enum cal_reason cal_plane_deck_refine(const struct ellipsoid_acc *mag, const struct cal_rotation_acc *dip,
                                      const struct cal_plane_turn *turn, int hz_prior_known,
                                      float tilt_rms_deg, float tilt_max_deg, float max_residual_pct,
                                      float max_gap_deg, struct cal_result *io, struct cal_deck_info *info);

/* The same fit as resumable stages of bounded work (the firmware's solve job steps them
 * from its main loop; cal_plane_deck_refine() is this sequence run to completion, so the
 * results are identical bit for bit):
 *   why = cal_plane_deck_begin(&w, ...same arguments as cal_plane_deck_refine...);
 *   if (why == CAL_OK) {
 *       while (cal_plane_deck_iterate(&w)) {}           // the start, then half a Gauss–Newton
 *                                                       // iteration (or of the hold
 *                                                       // decision) per call
 *       why = cal_plane_deck_finish(&w);                // dip RMS, retained points, params
 *       if (why == CAL_OK) {
 *           while (cal_plane_deck_predict_begin(&w)) {} // covariance with the weak priors
 *           while (cal_plane_deck_predict(&w, k)) {}    // k of the 36 test attitudes per call
 *           why = cal_plane_deck_end(&w);               // io and info written
 *       }
 *   }
 * A level turn (info->used = 0) passes through every stage with io unchanged. The work
 * keeps pointers to the moments, io and info (turn is copied): they must stay in place and
 * unchanged until the end. */
struct cal_plane_deck_problem {
    const struct ellipsoid_acc *mag;
    const struct cal_rotation_acc *dip;
    float field_ut;          /* F: fixes the scale */
    float s;                 /* unit of h in θ (the ellipsoid scale) */
    float wm, wd;            /* block weights: 1 / residual RMS (µT) */
    float prior[CAL_DECK_PARAMS];
    float prior_w[CAL_DECK_PARAMS];   /* 1/σ of the prior; 0: none */
    float rot_w;             /* 1/σ of the prior W12 = W21 (no rotation about the vertical) */
    float sin2_dip;          /* sin² dip of the plain solution: the magnitude rows' noise */
    float noise_var;         /* σ² (µT²) of the field noise, from the plain solution */
    int debias;              /* DEBIAS run: steps remove the noise's share (2: σ² and the
                              * weights still to be taken, 1: fixed) */
    float debias_step0;      /* the DEBIAS run's first step (largest |δ|): its convergence
                              * is judged against it */
    float debias_step_last, debias_step_prev;   /* its last two steps (largest |δ|) */
    int along_path;          /* 1: cal_plane_deck_step_apply steps along the path, 0:
                              * straight (a turn under CAL_DECK_PATH_MIN_TILT_DEG) */
};

enum cal_deck_phase {
    CAL_DECK_PHASE_DONE = 0,        /* nothing more to do: why says how it ended */
    CAL_DECK_PHASE_START,           /* the 2-D start's vertical field, the priors */
    CAL_DECK_PHASE_FIRST_RUN,       /* Gauss–Newton with the weak priors */
    CAL_DECK_PHASE_HOLD,            /* data-only errors: which terms to hold */
    CAL_DECK_PHASE_SECOND_RUN,      /* Gauss–Newton with the held terms */
    CAL_DECK_PHASE_DEBIAS,          /* Gauss–Newton without the noise's share (above) */
    CAL_DECK_PHASE_FINISH,          /* dip check, retained points, parameters */
    CAL_DECK_PHASE_PREDICT_BEGIN,   /* covariance for the prediction */
    CAL_DECK_PHASE_PREDICT,         /* test attitudes of the heading figure */
    CAL_DECK_PHASE_PREDICTED,       /* io to be written */
};

/* The runs step along the path (cal_plane_deck_step_apply) only on a turn that tilts
 * this much: on a calmer deck the path follows the W33–hz valley the data leave flat, and
 * the hold decision, made where the free run ends, changes (docs/benchmarks.md, round
 * nine). Between the calm tables' ±4° (4.5° at most) and the ±5° replay (5.0°), away
 * from both. */
#define CAL_DECK_PATH_MIN_TILT_DEG 6.0f

/* Test attitudes of the reported figure: 12 headings at level, at +tilt roll, +tilt pitch. */
#define CAL_DECK_PREDICT_ATTITUDES 36
/* The packed triangle of the Givens QR: 12 parameters and the residual column. */
#define CAL_DECK_TRI ((CAL_DECK_PARAMS + 1) * (CAL_DECK_PARAMS + 2) / 2)
/* The covariance's packed upper triangle. */
#define CAL_DECK_COV (CAL_DECK_PARAMS * (CAL_DECK_PARAMS + 1) / 2)

struct cal_plane_deck_work {
    enum cal_deck_phase phase;
    enum cal_reason why;
    int it;                             /* iteration within the current run */
    int half;                           /* 1: the triangle's magnitude rows are in */
    int attitude;                       /* next test attitude */
    int tri_ready;                      /* 1: tri holds the prediction's triangle (the kept
                                         * DEBIAS run's last one) */
    int count;
    struct cal_plane_turn turn;         /* copied: the caller's may go */
    float tilt_max_deg, max_residual_pct, max_gap_deg;
    struct cal_result *io;
    struct cal_deck_info *info;
    struct cal_plane_deck_problem p;
    float t[CAL_DECK_PARAMS];           /* θ */
    float weak_w[CAL_DECK_PARAMS];      /* the weak priors' 1/σ (the prediction's) */
    float horiz0;                       /* the 2-D start's horizontal field */
    float field_start_ut;               /* F of the default start (hz from the roll or its
                                         * prior, W33 = 1) */
    int dip_start;                      /* 1: the start's W₃ and hz came from the dip rows */
    mat3f_t w;
    vec3f_t h;
    float horiz, vert, horiz_fit, vert_fit, tilt_eval;
    float ss, sigma_deg;
    /* The other solution of the bias correction (the plain one when θ is corrected, the
     * rejected correction when not), and the largest heading shift between it and θ over
     * the test attitudes (deg). */
    float shift_max_deg;
    float t_ref[CAL_DECK_PARAMS];
    float t_first[CAL_DECK_PARAMS];     /* the DEBIAS run's first step: the first-order
                                         * correction, the shift's alternative when the run
                                         * went far off (info->bias_unknown: that too) */
    /* hz held without an expected field: its assumed error (θ's units; 0: not held so)
     * and the largest heading error it leaves over the test attitudes (deg). */
    float hz_assumed_sigma, hz_assumed_max_deg;
    /* The triangle being built; once inverted, the covariance (packed upper triangle) and
     * W⁻¹ for the prediction's test attitudes. */
    union {
        float tri[CAL_DECK_TRI];
        struct {
            float cov[CAL_DECK_COV];
            mat3f_t winv;
        };
    };
};

enum cal_reason cal_plane_deck_begin(struct cal_plane_deck_work *w, const struct ellipsoid_acc *mag,
                                     const struct cal_rotation_acc *dip, const struct cal_plane_turn *turn,
                                     int hz_prior_known, float tilt_rms_deg, float tilt_max_deg,
                                     float max_residual_pct, float max_gap_deg, struct cal_result *io,
                                     struct cal_deck_info *info);
/* Returns 1 while more calls are needed. */
int cal_plane_deck_iterate(struct cal_plane_deck_work *w);
enum cal_reason cal_plane_deck_finish(struct cal_plane_deck_work *w);
/* Returns 1 while more calls are needed (two; one when the kept DEBIAS run's last
 * triangle is the prediction's: nothing held). */
int cal_plane_deck_predict_begin(struct cal_plane_deck_work *w);
/* Up to `attitudes` test attitudes; returns 1 while more are left. */
int cal_plane_deck_predict(struct cal_plane_deck_work *w, int attitudes);
enum cal_reason cal_plane_deck_end(struct cal_plane_deck_work *w);

/* The heading's gradient ∂ψ/∂θ (deg per unit of θ; θ = W11, W12, W21, W22, W13, W23, W31,
 * W32, W33, h/s) at a test attitude: carrier → NED rotation c_carrier_to_ned, the reading
 * mag_carrier_ut whose corrected field W·(m − h) has the horizontal magnitude horiz_ut and
 * points north. Analytic: the prediction's 36 attitudes need it 36 times. */
void cal_plane_deck_heading_gradient(const struct cal_plane_deck_problem *p, const float *theta,
                                     const mat3f_t *c_carrier_to_ned, vec3f_t mag_carrier_ut, float horiz_ut,
                                     float *grad);

/* θ + δ along the path the Gauss–Newton runs take (θ, δ as in
 * cal_plane_deck_heading_gradient): W + δW, and h moved so that W·(c − h) moves linearly
 * along the step for any c, h₁ = h + W₁⁻¹·W·δh; the dip block (linear in W and W·(c − h))
 * is then linear along the step. The straight step instead when p->along_path is 0 (a turn
 * under CAL_DECK_PATH_MIN_TILT_DEG), an h term is held by its prior (whose row is linear
 * in θ), or W₁ is singular. */
void cal_plane_deck_step_apply(const struct cal_plane_deck_problem *p, const float *theta, const float *delta,
                               float *out);

/* 1 when a DEBIAS run's correction (W, h as in cal_plane_deck_debias_ok) is already too
 * large for the guard by more than its remaining steps can change it, if the run goes on
 * contracting as its last two steps did (largest |δ| of θ, units of θ; s: the unit of h
 * in θ): by ρ ≤ ½, each term moves at most last·ρ/(1 − ρ) more. Twice that is allowed
 * for: for a contraction that is not quite geometric, and for h's step being W₁⁻¹·W·δh
 * rather than δh (a second-order difference). */
int cal_plane_deck_refusal_known(const mat3f_t *w_plain, vec3f_t h_plain, const mat3f_t *w_corr, vec3f_t h_corr,
                                 float field_ut, float s, float last_step, float prev_step);

/* The guard of the noise-bias correction (above): 1 when the corrected W, h (carrier frame,
 * µT) may replace the plain least-squares ones: the correction run converged, it is small
 * (|ΔW| ≤ CAL_DECK_DEBIAS_MAX_REL·|W| Frobenius, |Δh| ≤ CAL_DECK_DEBIAS_MAX_REL·field_ut),
 * the corrected W's symmetric part is positive definite and its parameters are valid
 * (onsite_params_valid). O(1). */
int cal_plane_deck_debias_ok(const mat3f_t *w_plain, vec3f_t h_plain, const mat3f_t *w_corr, vec3f_t h_corr,
                             float field_ut, int converged);

#endif /* CALIB_CAL_PLANE_DECK_H */
