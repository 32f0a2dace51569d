/* PLANE_CIRCLE / PLANE_POINTS: tracking, 2-D solve, mapping into eq. 8 parameters. */
#include "calib/cal_plane.h"
#include "calib/attitude.h"
#include "calib/cal_coverage.h"
#include "calib/linalg.h"
#include "calib/angles.h"

#include <math.h>
#include <stddef.h>
#include "calib/trig.h"

/* A horizontal field below this cannot give a heading (near the magnetic poles). */
#define MIN_HORIZ_UT 2.0f

static float wrap180(float d)
{
    return angle_wrap_180(d);
}

void cal_circle_tracker_init(struct cal_circle_tracker *t)
{
    t->box_min_x = t->box_max_x = t->box_min_y = t->box_max_y = 0.0f;
    t->anchor_x = t->anchor_y = 0.0f;
    t->since_anchor = 0;
    t->last_chord_deg = 0.0f;
    t->have_chord = 0;
    t->unwrapped_deg = 0.0f;
    t->max_step_deg = 0.0f;
    t->samples = 0;
    t->tilted = 0;
    t->too_fast = 0;
    t->pitch_sum_deg = t->roll_sum_deg = t->tilt_sq_sum_deg2 = t->tilt_max_deg = 0.0f;
    cal_turn_bins_init(&t->bins);
    t->last_x_ut = t->last_y_ut = t->last_step_ut = 0.0f;
    t->typ_turn_deg = 0.0f;
    t->hole_pending = 0;
    t->after_hole = 0;
}

unsigned cal_circle_tracker_add(struct cal_circle_tracker *t, float x_ut, float y_ut,
                                float pitch_deg, float roll_deg, float tilt_limit_deg)
{
    unsigned flags = 0;
    if (!isfinite(x_ut) || !isfinite(y_ut) || !(fabsf(pitch_deg) <= tilt_limit_deg) ||
        !(fabsf(roll_deg) <= tilt_limit_deg)) {
        t->tilted++;
        return CIRCLE_TILTED;
    }
    if (t->samples == 0) {
        t->box_min_x = t->box_max_x = t->anchor_x = x_ut;
        t->box_min_y = t->box_max_y = t->anchor_y = y_ut;
    }
    t->box_min_x = fminf(t->box_min_x, x_ut);
    t->box_max_x = fmaxf(t->box_max_x, x_ut);
    t->box_min_y = fminf(t->box_min_y, y_ut);
    t->box_max_y = fmaxf(t->box_max_y, y_ut);
    t->since_anchor++;
    /* A step far beyond the last one: the trace jumped over a hole (cal_plane_turn.h). */
    if (t->samples > 0) {
        const float step = hypotf(x_ut - t->last_x_ut, y_ut - t->last_y_ut);
        if (step > fmaxf(CAL_TURN_HOLE_STEP_RATIO * t->last_step_ut, CAL_TURN_HOLE_MIN_STEP_UT)) {
            t->hole_pending = 1;
        }
        t->last_step_ut = step;
    }
    t->last_x_ut = x_ut;
    t->last_y_ut = y_ut;
    float dx = x_ut - t->anchor_x, dy = y_ut - t->anchor_y;
    if (hypotf(dx, dy) >= CAL_PLANE_MIN_CHORD_UT) {
        /* Eq. 3 sign: the field turns counter-clockwise when the carrier turns clockwise. */
        float chord = -atan2f(dy, dx) * DEG_PER_RAD;
        if (t->have_chord) {
            float turn = wrap180(chord - t->last_chord_deg);
            const float before = t->unwrapped_deg;
            t->unwrapped_deg += turn;
            /* The directions this chord passed (cal_plane_turn.h): a chord across a hole
             * fills none, and the one after it only its own typical turn. */
            const float a = fabsf(turn);
            const int hole = t->hole_pending || !(a <= CAL_TURN_BINS_FILL_MAX_DEG);
            if (hole) {
                t->after_hole = 1;
            } else if (t->after_hole) {
                cal_turn_bins_fill(&t->bins, t->unwrapped_deg - 0.5f * t->typ_turn_deg,
                                   t->unwrapped_deg + 0.5f * t->typ_turn_deg);
                t->after_hole = 0;
            } else {
                cal_turn_bins_fill(&t->bins, fminf(before, t->unwrapped_deg) - 0.5f * a,
                                   fmaxf(before, t->unwrapped_deg) + 0.5f * a);
                t->typ_turn_deg = a;
            }
            float step = fabsf(turn) / (float)t->since_anchor;
            t->max_step_deg = fmaxf(t->max_step_deg, step);
            if (step > CAL_PLANE_MAX_STEP_DEG) {
                t->too_fast++;
                flags |= CIRCLE_TOO_FAST;
            }
        }
        t->since_anchor = 0;
        t->hole_pending = 0;
        t->last_chord_deg = chord;
        t->have_chord = 1;
        t->anchor_x = x_ut;
        t->anchor_y = y_ut;
    }
    t->samples++;
    float tilt = fmaxf(fabsf(pitch_deg), fabsf(roll_deg));
    t->pitch_sum_deg += pitch_deg;
    t->roll_sum_deg += roll_deg;
    t->tilt_sq_sum_deg2 += pitch_deg * pitch_deg + roll_deg * roll_deg;
    t->tilt_max_deg = fmaxf(t->tilt_max_deg, tilt);
    if (fabsf(t->unwrapped_deg) >= 360.0f) {
        flags |= CIRCLE_COMPLETE;
    }
    return flags;
}

void cal_plane_options_default(struct cal_plane_options *opt)
{
    opt->tilt_limit_deg = CAL_PLANE_TILT_LIMIT_DEG;
    /* 64 retained points balanced over 24 sectors leave gaps of ~15°; 30° means a part
     * of the turn was missed or rushed. */
    opt->circle_max_gap_deg = 30.0f;
    opt->max_gap_deg = 120.0f;
    opt->max_residual_pct = 2.0f;
    opt->expected_field_ut = 0.0f;
    opt->expected_dip_deg = NAN;
}

static vec3f_t level_of(vec3f_t mag, vec3f_t acc, float *tilt_deg)
{
    struct attitude att;
    attitude_compute(acc, mag, &att);
    *tilt_deg = fmaxf(fabsf(att.pitch_deg), fabsf(att.roll_deg));
    if (att.flags & (ATT_ACC_INVALID | ATT_MAG_INVALID)) {
        *tilt_deg = INFINITY;
    }
    return att.level_mag;
}

static float corrected_angle_deg(const struct ellipse_solution *s, vec3f_t p)
{
    float dx = p.x - s->hard_x_ut, dy = p.y - s->hard_y_ut;
    float x = s->w[0][0] * dx + s->w[0][1] * dy, y = s->w[1][0] * dx + s->w[1][1] * dy;
    return angle_wrap_360(-atan2f(y, x) * DEG_PER_RAD);
}

float cal_plane_coverage_pct(const struct ellipse_solution *sol, const vec3f_t *level_ut, int n,
                             float *max_gap_deg)
{
    unsigned char hit[CAL_PLANE_SECTORS] = {0};
    float ang[CAL_POINT_BUFFER_MAX];
    int count = 0;
    if (n > CAL_POINT_BUFFER_MAX) {
        n = CAL_POINT_BUFFER_MAX;
    }
    for (int i = 0; i < n; i++) {
        float a = corrected_angle_deg(sol, level_ut[i]);
        int s = (int)(a / (360.0f / CAL_PLANE_SECTORS));
        s = (s < 0) ? 0 : (s >= CAL_PLANE_SECTORS ? CAL_PLANE_SECTORS - 1 : s);
        count += !hit[s];
        hit[s] = 1;
        /* Insertion sort: n <= 64, O(n^2) compares but one atan2 a point. */
        int j = i;
        while (j > 0 && ang[j - 1] > a) {
            ang[j] = ang[j - 1];
            j--;
        }
        ang[j] = a;
    }
    float gap = (n > 0) ? 360.0f : 0.0f;
    if (n > 1) {
        gap = ang[0] + 360.0f - ang[n - 1];   /* across north */
        for (int i = 1; i < n; i++) {
            gap = fmaxf(gap, ang[i] - ang[i - 1]);
        }
    }
    if (max_gap_deg) {
        *max_gap_deg = gap;
    }
    return 100.0f * (float)count / (float)CAL_PLANE_SECTORS;
}

static enum cal_reason fail(struct cal_result *out, enum cal_reason why)
{
    onsite_params_identity(&out->params);
    out->quality.reason = why;
    return why;
}

/* Common tail: plausibility, eq. 8 mapping, quality, from the fit's residual RMS (µT) and
 * the mean vertical of the levelled points (µT); n_figure: the point count the heading
 * figure is taken with. */
static enum cal_reason finish(const struct ellipse_solution *sol, float residual_rms_ut, float mean_z, int n_figure,
                              int n_params, const struct cal_plane_options *opt, struct cal_result *out)
{
    struct cal_quality *q = &out->quality;
    q->field_ut = sol->radius_ut;
    if (!(sol->radius_ut >= MIN_HORIZ_UT && sol->radius_ut <= CAL_FIELD_MAX_UT)) {
        return fail(out, CAL_FAIL_FIELD_IMPLAUSIBLE);
    }
    q->residual_rms_ut = residual_rms_ut;
    q->residual_pct = 100.0f * q->residual_rms_ut / sol->radius_ut;
    if (!(q->residual_pct <= opt->max_residual_pct)) {
        return fail(out, CAL_FAIL_RESIDUAL_TOO_LARGE);
    }
    /* Vertical hard iron: only with a known vertical field (F·sin dip). */
    float hz = 0.0f;
    if (opt->expected_field_ut > 0.0f && isfinite(opt->expected_dip_deg)) {
        hz = mean_z - opt->expected_field_ut * trig_sinf(opt->expected_dip_deg * RAD_PER_DEG);
    }
    mat3f_t a = {{{sol->w[0][0], sol->w[0][1], 0.0f}, {sol->w[1][0], sol->w[1][1], 0.0f},
                  {0.0f, 0.0f, 1.0f}}};
    vec3f_t h = vec3f(sol->hard_x_ut, sol->hard_y_ut, hz);
    out->hard_iron_ut = h;
    out->soft_w = a;
    out->rotation = mat3f_identity();
    onsite_params_from_hard_soft(&out->params, &a, h);
    if (!onsite_params_valid(&out->params)) {
        return fail(out, CAL_FAIL_NUMERICAL);
    }
    /* Dip from the horizontal/vertical ratio of the levelled points. */
    q->dip_deg = atan2f(mean_z - hz, sol->radius_ut) * DEG_PER_RAD;
    /* The 2-D fit absorbs its own n_params degrees of freedom. */
    q->heading_error_deg = cal_heading_error_from_residual_deg(q->residual_rms_ut, n_figure, n_params, n_params,
                                                               sol->radius_ut);
    q->reason = CAL_OK;
    return CAL_OK;
}

/* The points' residual RMS and mean vertical (PLANE_POINTS). */
static float points_residual(const struct ellipse_solution *sol, const vec3f_t *level, int n, float *mean_z)
{
    float ss = 0.0f, z = 0.0f;
    for (int i = 0; i < n; i++) {
        float dx = level[i].x - sol->hard_x_ut, dy = level[i].y - sol->hard_y_ut;
        float x = sol->w[0][0] * dx + sol->w[0][1] * dy, y = sol->w[1][0] * dx + sol->w[1][1] * dy;
        float r = hypotf(x, y) - sol->radius_ut;
        ss += r * r;
        z += level[i].z;
    }
    *mean_z = z / (float)n;
    return sqrtf(ss / (float)n);
}

static void start(struct cal_result *out, int n_acc, int n)
{
    cal_quality_reset(&out->quality);
    out->quality.level_only = 1;
    out->quality.points_used = n_acc;
    out->quality.points_refined = n;
    out->hard_iron_ut = vec3f(0.0f, 0.0f, 0.0f);
    out->soft_w = mat3f_identity();
    out->rotation = mat3f_identity();
}

/* Levelled retained points and the tilt check. */
static enum cal_reason level_points(const vec3f_t *mag_ut, const vec3f_t *acc_g, int n,
                                    float tilt_limit_deg, vec3f_t *level)
{
    for (int i = 0; i < n; i++) {
        if (!vec3f_is_finite(mag_ut[i]) || !vec3f_is_finite(acc_g[i])) {
            return CAL_FAIL_INVALID_INPUT;
        }
        float tilt;
        level[i] = level_of(mag_ut[i], acc_g[i], &tilt);
        if (!(tilt <= tilt_limit_deg)) {
            return CAL_FAIL_NOT_LEVEL;
        }
    }
    return CAL_OK;
}

enum cal_reason cal_plane_circle_solve(const struct ellipse_acc *acc, const struct cal_plane_turn *turn,
                                       const struct cal_plane_options *opt, struct cal_result *out)
{
    start(out, acc->count, 0);
    if (acc->count < 5 || turn->n < 5) {
        return fail(out, CAL_FAIL_TOO_FEW_POINTS);
    }
    /* Every sample in the fit was within the limit (the tracker's largest tilt). */
    if (!(turn->tilt_max_deg <= opt->tilt_limit_deg)) {
        return fail(out, CAL_FAIL_NOT_LEVEL);
    }
    struct ellipse_solution sol;
    enum cal_reason r = ellipse_fit_solve(acc, &sol);
    if (r != CAL_OK) {
        return fail(out, r);
    }
    out->quality.coverage_pct = turn->coverage_pct;
    if (!(turn->gap_deg <= opt->circle_max_gap_deg)) {
        return fail(out, CAL_FAIL_POOR_COVERAGE);
    }
    /* The residual from the moments, over every sample; the fit's heading figure counts
     * every sample too: the sensor noise is white at the sample rate, so each sample is an
     * independent observation (σ² p/N over the turn, cal_plane_predict.h). The reading's
     * own noise is the session's to add (cal_plane_reading_sigma_deg). */
    return finish(&sol, cal_ellipse_residual_rms_ut(acc, &sol), turn->mean_vert_ut, acc->count, 5, opt, out);
}

/* Circle through >= 4 points: x² + y² + D x + E y + F = 0 by least squares (centred). */
static enum cal_reason circle_fit(const vec3f_t *level, int n, struct ellipse_solution *sol)
{
    float cx = level[0].x, cy = level[0].y;
    float ata[9] = {0}, atb[3] = {0};
    for (int i = 0; i < n; i++) {
        float x = level[i].x - cx, y = level[i].y - cy;
        float row[3] = {x, y, 1.0f};
        float rhs = -(x * x + y * y);
        for (int a = 0; a < 3; a++) {
            atb[a] += row[a] * rhs;
            for (int b = 0; b < 3; b++) {
                ata[a * 3 + b] += row[a] * row[b];
            }
        }
    }
    if (linalg_cholesky_solve(ata, atb, 3) != 0) {
        return CAL_FAIL_POOR_COVERAGE;
    }
    float ux = -0.5f * atb[0], uy = -0.5f * atb[1];
    float r2 = ux * ux + uy * uy - atb[2];
    if (!(r2 > 0.0f) || !isfinite(r2)) {
        return CAL_FAIL_NOT_ELLIPSOID;
    }
    sol->hard_x_ut = cx + ux;
    sol->hard_y_ut = cy + uy;
    sol->w[0][0] = sol->w[1][1] = 1.0f;
    sol->w[0][1] = sol->w[1][0] = 0.0f;
    sol->radius_ut = sqrtf(r2);
    sol->axis_ratio = 1.0f;
    sol->sigma_ratio = 0.0f;
    return CAL_OK;
}

enum cal_reason cal_plane_points_solve(const vec3f_t *mag_ut, const vec3f_t *acc_g, int n,
                                       const struct cal_plane_options *opt, struct cal_result *out)
{
    start(out, n, n);
    if (n > CAL_POINT_BUFFER_MAX) {
        return fail(out, CAL_FAIL_INVALID_INPUT);
    }
    if (n < 4) {
        return fail(out, CAL_FAIL_TOO_FEW_POINTS);
    }
    vec3f_t level[CAL_POINT_BUFFER_MAX];
    enum cal_reason r = level_points(mag_ut, acc_g, n, opt->tilt_limit_deg, level);
    if (r != CAL_OK) {
        return fail(out, r);
    }
    struct ellipse_solution sol;
    int n_params;
    if (n >= 5) {
        struct ellipse_acc acc;
        ellipse_acc_init(&acc, 0.0f);
        for (int i = 0; i < n; i++) {
            ellipse_acc_add(&acc, level[i].x, level[i].y);
        }
        r = ellipse_fit_solve(&acc, &sol);
        n_params = 5;
    } else {
        r = circle_fit(level, n, &sol);
        n_params = 3;
    }
    if (r != CAL_OK) {
        return fail(out, r);
    }
    float gap;
    out->quality.coverage_pct = cal_plane_coverage_pct(&sol, level, n, &gap);
    if (!(gap <= opt->max_gap_deg)) {
        return fail(out, CAL_FAIL_POOR_COVERAGE);
    }
    float mean_z;
    float rms = points_residual(&sol, level, n, &mean_z);
    return finish(&sol, rms, mean_z, n, n_params, opt, out);
}
