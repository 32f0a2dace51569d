#include "firmware/cal_session_plane.h"

#include <math.h>
#include <string.h>

#include "calib/attitude.h"
#include "calib/angles.h"
#include "calib/cal_plane_deck.h"
#include "calib/cal_plane_predict.h"


int session_plane_circle_sample(struct cal_session *s, uint64_t t_us, const struct compass_reading *r,
                                const struct compass_model *model)
{
    if (s->circle_timed == 0u) {
        s->circle_first_us = t_us;
    }
    s->circle_last_us = t_us;
    s->circle_timed++;
    /* Plane calibrations work in the carrier frame on the field they are to correct: the
     * chain without the active on-site correction. */
    struct compass_reading u;
    compass_correct_uncalibrated(model, r->mag_sensor_ut, r->acc_sensor_g, r->valid, &u);
    if (u.att.flags & (ATT_ACC_INVALID | ATT_MAG_INVALID)) {
        return 0;
    }
    /* On a rolling deck the vertical hard iron smears the levelled trace by hz·t (t: the
     * levelled carrier z axis); the tracker and the 2-D start follow it with hz removed
     * (0 on a level turn). */
    struct attitude z_axis;
    attitude_compute(u.acc_carrier_g, vec3f(0.0f, 0.0f, 1.0f), &z_axis);
    cal_deck_hz_est_add(&s->hz_est, u.att.level_mag.x, u.att.level_mag.y, z_axis.level_mag.x, z_axis.level_mag.y);
    const float hz = cal_deck_hz_est_ut(&s->hz_est);
    const float px = u.att.level_mag.x - hz * z_axis.level_mag.x, py = u.att.level_mag.y - hz * z_axis.level_mag.y;
    /* Up to the deck's tilt limit: a rolling deck is tilted most of the time. */
    unsigned flags = cal_circle_tracker_add(&s->tracker, px, py, u.att.pitch_deg, u.att.roll_deg,
                                            CAL_DECK_TILT_LIMIT_DEG);
    if (!(flags & CIRCLE_TILTED) && ellipse_acc_add(&s->plane_acc, px, py) == CAL_OK) {
        /* The turn's sums (mean vertical) and the rolling-deck fit's moments (carrier
         * frame; the deck's, and the disturbance reference's: no points are kept). */
        cal_plane_level_acc_add(&s->level_acc, u.mag_carrier_ut, u.acc_carrier_g);
        (void)ellipsoid_acc_add(&s->acc, u.mag_carrier_ut);
        (void)cal_rotation_acc_add(&s->rot_acc, u.mag_carrier_ut, u.acc_carrier_g);
    }
    return (flags & CIRCLE_COMPLETE) != 0;
}

static void plane_options(const struct cal_session *s, struct cal_plane_options *opt)
{
    cal_plane_options_default(opt);
    if (s->expected_field_ut > 0.0f) {
        opt->expected_field_ut = s->expected_field_ut;
        opt->expected_dip_deg = s->expected_dip_deg;
    }
}

/* The plane solvers return eq. 8 in the frame they were given (the carrier's); the device
 * applies eq. 8 in the sensor frame: A_sensor = Rᵀ·A_carrier·R, c_sensor = Rᵀ·c_carrier. */
static void carrier_to_sensor_frame(struct onsite_params *p, const mat3f_t *R_carrier_sensor)
{
    mat3f_t rt = mat3f_transpose(R_carrier_sensor);
    mat3f_t ar = mat3f_mul(&p->a, R_carrier_sensor);
    p->a = mat3f_mul(&rt, &ar);
    p->c = mat3f_mul_vec(&rt, p->c);
}

static enum cal_reason circle_solve(struct cal_session *s)
{
    const struct cal_circle_tracker *t = &s->tracker;
    struct cal_quality *q = &s->result.quality;
    q->points_used = t->samples;
    q->level_only = 1;
    q->coverage_pct = fminf(100.0f, fabsf(t->unwrapped_deg) / 3.6f);
    const int seen = t->samples + t->tilted;
    if (seen > 0 && (float)t->tilted > CAL_PLANE_MAX_BAD_SHARE * (float)seen) {
        return CAL_FAIL_NOT_LEVEL;
    }
    if (t->too_fast > 0 && t->max_step_deg > CAL_PLANE_MAX_STEP_DEG) {
        return CAL_FAIL_TOO_FAST;
    }
    /* A platform tilted on average is not a level turn, rolling or not. */
    const float n_acc = (float)(t->samples > 0 ? t->samples : 1);
    if (fabsf(t->pitch_sum_deg / n_acc) > CAL_PLANE_TILT_LIMIT_DEG ||
        fabsf(t->roll_sum_deg / n_acc) > CAL_PLANE_TILT_LIMIT_DEG) {
        return CAL_FAIL_NOT_LEVEL;
    }
    /* At END the turn may be just short of 360° (the tracker counts chords, so it lags by
     * one chord of a few degrees); the solver's own heading-gap test (≤ 30°) decides the
     * rest. Automatic END comes at a full 360°. On a rolling deck the tracker can lose part
     * of the turn while the running hz is still settling (the first few roll periods):
     * there the corrected headings' gap (≤ CAL_DECK_MAX_GAP_DEG) judges the turn. */
    const float tilt_rms_deg = sqrtf(t->tilt_sq_sum_deg2 / n_acc);
    const int deck = tilt_rms_deg >= CAL_DECK_MIN_TILT_RMS_DEG;
    if (!deck && fabsf(t->unwrapped_deg) < CAL_PLANE_END_MIN_TURN_DEG) {
        return CAL_FAIL_INCOMPLETE_TURN;
    }
    struct cal_plane_options opt;
    plane_options(s, &opt);
    struct cal_plane_turn turn;
    cal_plane_turn_make(&t->bins, &s->level_acc, t->tilt_max_deg, &turn);
    turn.hz_roll_ut = cal_deck_hz_est_ut(&s->hz_est);
    const float max_residual_pct = opt.max_residual_pct;
    s->deck.used = 0;
    s->deck.tilt_rms_deg = tilt_rms_deg;
    s->deck.tilt_max_deg = t->tilt_max_deg;
    s->deck.hz_source = (opt.expected_field_ut > 0.0f) ? CAL_DECK_HZ_EXPECTED : CAL_DECK_HZ_ZERO;
    s->deck.couplings_fitted = 0;
    s->deck.rotation_fitted = 0;
    if (deck) {
        /* The 2-D fit is only the start: the tilts blur it until the deck fit runs. */
        opt.tilt_limit_deg = CAL_DECK_TILT_LIMIT_DEG;
        opt.max_residual_pct = CAL_DECK_START_MAX_RESIDUAL_PCT;
        opt.circle_max_gap_deg = CAL_DECK_START_MAX_GAP_DEG;
    }
    enum cal_reason why = cal_plane_circle_solve(&s->plane_acc, &turn, &opt, &s->result);
    if (why == CAL_OK && deck) {
        /* The rolling-deck fit's stages follow (session_plane_deck_*). */
        why = cal_plane_deck_begin(&s->job.deck, &s->acc, &s->rot_acc, &turn, opt.expected_field_ut > 0.0f,
                                   tilt_rms_deg, t->tilt_max_deg, max_residual_pct,
                                   CAL_DECK_MAX_GAP_DEG, &s->result, &s->deck);
        s->job.plane_deck = 1;
    }
    return why;
}

/* PLANE_POINTS with reference headings. With 5 or more points the field is corrected first
 * (the 2-D fit, exact for hard and soft iron at level); the deviation curve then carries
 * only what no field correction can see, the constant mounting offset A, and what is left.
 * With 4 points (or when the 2-D fit is not possible) the curve carries everything: the
 * classical compass swing on the factory-corrected headings. */
static enum cal_reason deviation_solve(struct cal_session *s)
{
    const struct cal_plane_point_set *p = &s->plane_points;
    float measured[CAL_PLANE_POINTS_MAX];
    struct cal_quality *q = &s->result.quality;
    onsite_params_identity(&s->result.params);
    if (p->n >= 5) {
        struct cal_result *field_fit = &s->job.plane_field_fit;
        struct cal_plane_options opt;
        plane_options(s, &opt);
        if (cal_plane_points_solve(p->mag_carrier_ut, p->acc_carrier_g, p->n, &opt, field_fit) == CAL_OK) {
            s->result.params = field_fit->params;
            q->residual_rms_ut = field_fit->quality.residual_rms_ut;
            q->residual_pct = field_fit->quality.residual_pct;
        }
    }
    /* The headings the curve is fitted to: carrier frame, the field fit (carrier frame too,
     * not yet mapped to the sensor frame) applied. */
    float field_sum = 0.0f, horiz_sum = 0.0f;
    for (int i = 0; i < p->n; i++) {
        vec3f_t m_carrier_ut = onsite_apply(&s->result.params, p->mag_carrier_ut[i]);
        struct attitude att;
        attitude_compute(p->acc_carrier_g[i], m_carrier_ut, &att);
        if (fabsf(att.pitch_deg) > CAL_PLANE_TILT_LIMIT_DEG || fabsf(att.roll_deg) > CAL_PLANE_TILT_LIMIT_DEG) {
            return CAL_FAIL_NOT_LEVEL;
        }
        if (att.flags & ATT_HEADING_UNDEFINED) {
            return CAL_FAIL_INVALID_INPUT;
        }
        measured[i] = att.heading_deg;
        field_sum += vec3f_norm(m_carrier_ut);
        horiz_sum += hypotf(att.level_mag.x, att.level_mag.y);
    }
    float rms = NAN;
    enum cal_reason why = cal_deviation_fit(measured, p->ref_heading_deg, p->n, &s->deviation, &rms);
    q->points_used = p->n;
    q->level_only = 1;
    q->heading_error_deg = rms;
    q->field_ut = p->n ? field_sum / (float)p->n : 0.0f;
    /* The figure: the curve's error and the reading's noise (cal_plane_predict.h), from the
     * captures' noise across the horizontal field. */
    float noise_deg = (p->n > 0 && horiz_sum > 0.0f)
                          ? DEG_PER_RAD * sqrtf(s->point_var_sum_ut2 / (float)p->n) * (float)p->n / horiz_sum
                          : 0.0f;
    q->heading_error_max_deg = cal_plane_deviation_predict_max_deg(rms, p->n, noise_deg);
    q->assumed_error_deg = 0.0f; /* the curve's A measures the rotation about the vertical */
    return why;
}

int session_plane_begin(struct cal_session *s)
{
    const struct cal_plane_point_set *p = &s->plane_points;
    enum cal_reason why;
    s->deviation.valid = 0;
    s->job.plane_deck = 0;
    if (s->mode == ONSITE_PLANE_CIRCLE) {
        why = circle_solve(s);
    } else if (s->ref_count > 0) {
        /* References on some points only: ambiguous, refuse rather than guess. */
        why = (s->ref_count == p->n) ? deviation_solve(s) : CAL_FAIL_INVALID_INPUT;
    } else {
        struct cal_plane_options opt;
        plane_options(s, &opt);
        why = cal_plane_points_solve(p->mag_carrier_ut, p->acc_carrier_g, p->n, &opt, &s->result);
    }
    s->job.plane_why = why;
    return s->job.plane_deck;
}

int session_plane_deck_iterate(struct cal_session *s)
{
    return cal_plane_deck_iterate(&s->job.deck);
}

int session_plane_deck_finish(struct cal_session *s)
{
    s->job.plane_why = cal_plane_deck_finish(&s->job.deck);
    return s->job.plane_why == CAL_OK;
}

int session_plane_deck_predict_begin(struct cal_session *s)
{
    return cal_plane_deck_predict_begin(&s->job.deck);
}

int session_plane_deck_predict(struct cal_session *s, int attitudes)
{
    return cal_plane_deck_predict(&s->job.deck, attitudes);
}

/* Samples in one POINT capture's time at the turn's sample rate; NAN when not known. */
static float circle_samples_per_reading(const struct cal_session *s)
{
    if (s->circle_timed < 2u || !(s->circle_last_us > s->circle_first_us)) {
        return NAN;
    }
    const float span_s = (float)(s->circle_last_us - s->circle_first_us) * 1e-6f;
    return (float)(s->circle_timed - 1u) / span_s * ((float)CAL_POINT_CAPTURE_US * 1e-6f);
}

enum cal_reason session_plane_finish(struct cal_session *s, const struct compass_model *model)
{
    enum cal_reason why = s->job.plane_why;
    if (s->job.plane_deck) {
        if (why == CAL_OK) {
            why = cal_plane_deck_end(&s->job.deck);
        }
        s->result.quality.rotation_observed = s->deck.rotation_fitted;
    }
    s->result.quality.level_only = 1;
    if (why == CAL_OK && !s->deviation.valid) {
        /* The reported figure: the fit's own error, the unseen rotation, coverage. */
        struct cal_quality *q = &s->result.quality;
        /* The heading gap: PLANE_CIRCLE's turn (the tracker's bins), or the points'. */
        const int n_points = s->plane_points.n;
        const float gap = (s->mode == ONSITE_PLANE_CIRCLE)
                              ? cal_turn_bins_gap_deg(&s->tracker.bins)
                              : cal_plane_points_missing_gap_deg(
                                    cal_plane_heading_gap_deg(&s->result.params, s->plane_points.mag_carrier_ut,
                                                              s->plane_points.acc_carrier_g, n_points),
                                    n_points);
        int deck = (s->mode == ONSITE_PLANE_CIRCLE) && s->deck.used;
        float fit_deg = q->heading_error_deg;
        if (s->mode == ONSITE_PLANE_POINTS && n_points > 0) {
            /* Points: σ from the captures' own noise (cal_plane_predict.h). */
            float f = cal_plane_points_fit_sigma_deg(q->residual_rms_ut, n_points,
                                                     sqrtf(s->point_var_sum_ut2 / (float)n_points),
                                                     q->field_ut /* the 2-D fit's radius: horizontal */);
            fit_deg = isfinite(f) ? f : fit_deg;
        }
        if (s->mode == ONSITE_PLANE_CIRCLE && !deck) {
            /* Level turn: the fit's σ²·5/N and one reading's own noise (cal_plane_predict.h). */
            float r = cal_plane_reading_sigma_deg(q->residual_rms_ut, q->field_ut, circle_samples_per_reading(s));
            fit_deg = isfinite(r) ? hypotf(fit_deg, r) : fit_deg;
        }
        /* A deck's vertical hard iron held without an expected field is assumed too (cal_plane_deck.h). */
        const float hz_deg = deck ? s->deck.hz_assumed_deg : 0.0f;
        q->heading_error_max_deg = hypotf(cal_plane_predict_max_deg(fit_deg, &s->result.params.a, gap,
                                                                    deck && s->deck.rotation_fitted, deck),
                                          hz_deg);
        q->assumed_error_deg =
            hypotf(cal_plane_assumed_deg(&s->result.params.a, deck && s->deck.rotation_fitted), hz_deg);
    }
    if (why == CAL_OK) {
        carrier_to_sensor_frame(&s->result.params, &model->R_carrier_sensor);
        if (!onsite_params_valid(&s->result.params)) {
            why = CAL_FAIL_NUMERICAL;
        }
    }
    return why;
}

enum cal_reason session_plane_solve(struct cal_session *s, const struct compass_model *model)
{
    if (session_plane_begin(s)) {
        while (session_plane_deck_iterate(s)) {
        }
        if (session_plane_deck_finish(s)) {
            while (session_plane_deck_predict_begin(s)) {
            }
            while (session_plane_deck_predict(s, CAL_DECK_PREDICT_ATTITUDES)) {
            }
        }
    }
    return session_plane_finish(s, model);
}

void session_plane_fill_pending(struct cal_session *s)
{
    struct onsite_record *r = &s->pending;
    r->level_only = 1;
    /* The record keeps rotation_observed = 0 for plane modes (onsite_record_valid); a
     * rotation the rolling deck determined is in the parameters and the RESULT/TERMS. */
    r->rotation_observed = 0;
    if (s->deviation.valid) {
        const struct deviation_params *d = &s->deviation;
        r->has_deviation = 1;
        r->deviation_deg[0] = d->a;
        r->deviation_deg[1] = d->b;
        r->deviation_deg[2] = d->c;
        r->deviation_deg[3] = d->d;
        r->deviation_deg[4] = d->e;
    }
}

int session_plane_circle_reference(const struct cal_session *s, const struct compass_model *model, float *field_ut,
                                   float *dip_deg)
{
    /* The pending sensor-frame parameters in the carrier frame, where the moments are:
     * A_carrier = R·A·Rᵀ, c_carrier = R·c (the inverse of carrier_to_sensor_frame). */
    const mat3f_t *r = &model->R_carrier_sensor;
    const mat3f_t rt = mat3f_transpose(r);
    const mat3f_t art = mat3f_mul(&s->pending.params.a, &rt);
    struct onsite_params p;
    p.a = mat3f_mul(r, &art);
    p.c = mat3f_mul_vec(r, s->pending.params.c);
    float field_sq = cal_plane_mean_field_sq_ut2(&s->acc, &p), vert = NAN, vert_var = NAN;
    if (cal_plane_vertical_stats(&s->rot_acc, &p, &vert, &vert_var) != 0 || !(field_sq > 0.0f)) {
        return -1;
    }
    /* The mean magnitude and dip (|b| and asin(gᵀb/|b|) about their means: second order). */
    *field_ut = sqrtf(field_sq);
    *dip_deg = asinf(fmaxf(-1.0f, fminf(1.0f, vert / *field_ut))) * DEG_PER_RAD;
    return (isfinite(*field_ut) && isfinite(*dip_deg)) ? 0 : -1;
}
