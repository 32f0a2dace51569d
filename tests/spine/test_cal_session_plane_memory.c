/* Issue 10 part 3, the plane modes: session state without a point buffer in PLANE_CIRCLE,
 * a small bounded one in PLANE_POINTS.
 * - sizes per mode, from sizeof/offsetof (printed for docs/calibration.md "Memory"), each
 *   plane mode within 1 KB (the rotation moments are their 12-column continuous form);
 * - PLANE_POINTS refuses the capture beyond CAL_PLANE_POINTS_MAX;
 * - PLANE_CIRCLE's disturbance reference from the moments equals the mean corrected field
 *   and dip of every sample taken through the pending model one by one (what the reference
 *   was with points), level and on a rolling deck;
 * - a turn with a hole is refused, a full one and one ended at 345° pass. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "firmware/cal_session.h"
#include "firmware/cal_solve_job.h"

#define PI_D 3.14159265358979323846
#define RATE_HZ 25.0

/* The bytes a mode uses while collecting: the header, the counters, the moments it feeds
 * and its part of the union (the capture in point modes). The solve job shares the
 * capture's memory and the result is not collecting state: both reported apart. */
static size_t header_bytes(void)
{
    return offsetof(struct cal_session, capture) +
           (offsetof(struct cal_session, acc) - offsetof(struct cal_session, point_var_sum_ut2));
}

/* From the circle part's first member to the end of its last (circle_timed: keep it last
 * in cal_session.h, or move this end marker with it). */
static size_t circle_branch_bytes(void)
{
    return offsetof(struct cal_session, circle_timed) + sizeof(((struct cal_session *)0)->circle_timed) -
           offsetof(struct cal_session, plane_acc);
}

static void sizes_per_plane_mode(void **state)
{
    (void)state;
    const size_t head = header_bytes();
    const size_t circle = head + sizeof(struct ellipsoid_acc) + sizeof(struct cal_rotation_acc) + circle_branch_bytes();
    const size_t points = head + sizeof(struct cal_capture) + sizeof(struct cal_plane_point_set);
    print_message("struct cal_session %zu B; header+counters %zu, capture %zu, solve job %zu, result part %zu "
                  "(cal_result %zu, deviation %zu, deck %zu, pending %zu)\n",
                  sizeof(struct cal_session), head, sizeof(struct cal_capture), sizeof(struct cal_solve_job),
                  sizeof(struct cal_session) - offsetof(struct cal_session, result), sizeof(struct cal_result),
                  sizeof(struct deviation_params), sizeof(struct cal_deck_info), sizeof(struct onsite_record));
    print_message("PLANE_CIRCLE: %zu B (ellipsoid %zu, 12-column rotation moments %zu, ellipse %zu, tracker %zu, "
                  "level sums %zu, hz %zu, turn timing %zu)\n",
                  circle, sizeof(struct ellipsoid_acc), sizeof(struct cal_rotation_acc), sizeof(struct ellipse_acc),
                  sizeof(struct cal_circle_tracker), sizeof(struct cal_plane_level_acc), sizeof(struct cal_deck_hz_est),
                  offsetof(struct cal_session, circle_timed) + sizeof(uint32_t) - offsetof(struct cal_session, circle_first_us));
    print_message("PLANE_POINTS: %zu B (capture %zu, %d points %zu)\n", points, sizeof(struct cal_capture),
                  CAL_PLANE_POINTS_MAX, sizeof(struct cal_plane_point_set));
    assert_true(circle <= 1024u);
    assert_true(points <= 1024u);
    /* The circle's branch holds no point: a handful of accumulators only. */
    assert_true(circle_branch_bytes() < 300u);
    /* The plane branch overlays the two modes' state. */
    assert_int_equal(offsetof(struct cal_session, plane_points), offsetof(struct cal_session, plane_acc));
}

static void reading(struct compass_reading *r, vec3f_t m, vec3f_t g)
{
    memset(r, 0, sizeof *r);
    r->valid = COMPASS_MAG_VALID | COMPASS_ACC_VALID;
    r->mag_sensor_ut = m;
    r->acc_sensor_g = g;
}

static void points_capped(void **state)
{
    (void)state;
    static struct cal_session s;
    struct compass_model model;
    compass_model_nominal(&model);
    uint64_t t = 1000000u;
    cal_session_start(&s, ONSITE_PLANE_POINTS, 0.0f, 0.0f, t);
    for (int k = 0; k < CAL_PLANE_POINTS_MAX; k++) {
        assert_int_equal(cal_session_point(&s, 0, 0.0f, t), CAL_OK);
        double a = 2.0 * PI_D * k / CAL_PLANE_POINTS_MAX;
        struct compass_reading r;
        reading(&r, vec3f((float)(20.0 * cos(a) + 5.0), (float)(-20.0 * sin(a) - 3.0), 40.0f), vec3f(0.0f, 0.0f, 1.0f));
        enum cal_event e = CAL_EVENT_NONE;
        for (int i = 0; i < 30 && e == CAL_EVENT_NONE; i++) {
            t += 40000u;
            e = cal_session_sample(&s, t, &r, &model);
        }
        assert_int_equal(e, CAL_EVENT_POINT_DONE);
    }
    assert_int_equal(cal_session_points(&s), CAL_PLANE_POINTS_MAX);
    assert_int_equal(cal_session_point(&s, 0, 0.0f, t), CAL_FAIL_INVALID_INPUT);
    /* The capped set still solves (a circle of 24 points about (5, -3)). */
    assert_int_equal(cal_session_end(&s, &model), CAL_OK);
    assert_true(fabsf(s.result.hard_iron_ut.x - 5.0f) < 0.01f && fabsf(s.result.hard_iron_ut.y + 3.0f) < 0.01f);
}

/* A turn of 1° per sample... as a ship makes it: heading psi(t), roll/pitch of amplitude
 * roll_deg/pitch_deg; field 49.8 µT at 62° dip; hard iron (-7.4, -1.5, 0), a little soft
 * iron. Samples whose heading is in [hole_lo, hole_hi) are not given. */
struct turn_spec {
    double turn_deg, roll_deg, pitch_deg, hole_lo, hole_hi;
};

static int sample_at(const struct turn_spec *sp, int k, vec3f_t *m_out, vec3f_t *g_out)
{
    const double n_samples = 60.0 * RATE_HZ;
    double t = k / RATE_HZ;
    double psi_deg = sp->turn_deg * k / n_samples;
    if (psi_deg >= sp->hole_lo && psi_deg < sp->hole_hi) {
        return 0;
    }
    double psi = psi_deg * PI_D / 180.0;
    double ph = sp->roll_deg * PI_D / 180.0 * sin(2.0 * PI_D * 0.15 * t);
    double th = sp->pitch_deg * PI_D / 180.0 * sin(2.0 * PI_D * 0.1 * t);
    double cp = cos(psi), spn = sin(psi), ct = cos(th), st = sin(th), cf = cos(ph), sf = sin(ph);
    double r[3][3] = {{cp * ct, cp * st * sf - spn * cf, cp * st * cf + spn * sf},
                      {spn * ct, spn * st * sf + cp * cf, spn * st * cf - cp * sf},
                      {-st, ct * sf, ct * cf}};
    double dip = 62.0 * PI_D / 180.0;
    double n[3] = {49.8 * cos(dip), 0.0, 49.8 * sin(dip)};
    double b[3], g[3];
    for (int i = 0; i < 3; i++) {
        b[i] = r[0][i] * n[0] + r[1][i] * n[1] + r[2][i] * n[2];
        g[i] = r[2][i];
    }
    double wobble = 0.03 * sin(1.7 * k);   /* deterministic "noise" */
    *m_out = vec3f((float)(1.03 * b[0] + 0.01 * b[1] - 7.4 + wobble), (float)(0.01 * b[0] + 0.98 * b[1] - 1.5 - wobble),
                   (float)(b[2] + 0.5 * wobble));
    *g_out = vec3f((float)g[0], (float)g[1], (float)g[2]);
    return 1;
}

static enum cal_reason run_turn(struct cal_session *s, const struct turn_spec *sp, const struct compass_model *model)
{
    uint64_t t = 1000000u;
    cal_session_start(s, ONSITE_PLANE_CIRCLE, 0.0f, 0.0f, t);
    for (int k = 0; k < (int)(60.0 * RATE_HZ) && s->state == CAL_SESSION_COLLECTING; k++) {
        vec3f_t m, g;
        t += (uint64_t)(1e6 / RATE_HZ);
        if (!sample_at(sp, k, &m, &g)) {
            continue;
        }
        struct compass_reading r;
        reading(&r, m, g);
        (void)cal_session_sample(s, t, &r, model);
    }
    if (s->state == CAL_SESSION_COLLECTING) {
        return cal_session_end(s, model);
    }
    while (cal_solve_job_step(s, model) != CAL_EVENT_SOLVED) {
    }
    return s->result.quality.reason;
}

/* The reference as it was taken from points, here over every sample: each through the
 * pending model, the mean of the corrected magnitude and dip. */
static void reference_one_by_one(const struct turn_spec *sp, const struct cal_session *s,
                                 const struct compass_model *model, double *field, double *dip)
{
    struct compass_model pending = *model;
    onsite_record_to_model(&s->pending, &pending);
    double fs = 0.0, ds = 0.0;
    int n = 0;
    for (int k = 0; k < (int)(60.0 * RATE_HZ); k++) {
        vec3f_t m, g;
        if (!sample_at(sp, k, &m, &g)) {
            continue;
        }
        struct compass_reading c;
        compass_correct_from_sensor(&pending, m, g, COMPASS_MAG_VALID | COMPASS_ACC_VALID, &c);
        fs += c.field_ut;
        ds += c.dip_deg;
        n++;
    }
    *field = fs / n;
    *dip = ds / n;
}

static void circle_reference_from_moments(void **state)
{
    (void)state;
    static struct cal_session s;
    struct compass_model model;
    compass_model_nominal(&model);
    const struct turn_spec level = {350.0, 0.0, 0.0, 0.0, 0.0}, deck = {350.0, 10.0, 6.0, 0.0, 0.0};
    const struct turn_spec *specs[2] = {&level, &deck};
    for (int i = 0; i < 2; i++) {
        assert_int_equal(run_turn(&s, specs[i], &model), CAL_OK);
        assert_int_equal(s.deck.used, i);
        double field, dip;
        reference_one_by_one(specs[i], &s, &model, &field, &dip);
        print_message("%s: reference %.4f uT %.4f deg from the moments, %.4f uT %.4f deg one by one; gap %.0f deg\n",
                      i ? "deck" : "level", (double)s.pending.field_ut, (double)s.pending.dip_deg, field, dip,
                      (double)cal_turn_bins_gap_deg(&s.tracker.bins));
        assert_true(fabs(s.pending.field_ut - field) < 0.02);
        assert_true(fabs(s.pending.dip_deg - dip) < 0.02);
    }
}

static void turn_with_hole_refused(void **state)
{
    (void)state;
    static struct cal_session s;
    struct compass_model model;
    compass_model_nominal(&model);
    const struct turn_spec full = {365.0, 0.0, 0.0, 0.0, 0.0};
    enum cal_reason full_why = run_turn(&s, &full, &model);
    print_message("full turn: %s, turned %.1f deg, samples %d\n", cal_reason_name(full_why),
                  (double)s.tracker.unwrapped_deg, s.tracker.samples);
    assert_int_equal(full_why, CAL_OK);
    assert_true(cal_turn_bins_gap_deg(&s.tracker.bins) <= 5.0f);
    const struct turn_spec short_end = {345.0, 0.0, 0.0, 0.0, 0.0};
    assert_int_equal(run_turn(&s, &short_end, &model), CAL_OK);
    assert_true(fabsf(cal_turn_bins_gap_deg(&s.tracker.bins) - 15.0f) <= 10.0f);
    const struct turn_spec holed = {365.0, 0.0, 0.0, 120.0, 170.0};
    enum cal_reason why = run_turn(&s, &holed, &model);
    print_message("turn with a 50 deg hole: %s\n", cal_reason_name(why));
    assert_true(why == CAL_FAIL_POOR_COVERAGE || why == CAL_FAIL_TOO_FAST);
    /* The same hole on a rolling deck. */
    const struct turn_spec holed_deck = {365.0, 10.0, 6.0, 120.0, 200.0};
    why = run_turn(&s, &holed_deck, &model);
    print_message("rolling turn with an 80 deg hole: %s\n", cal_reason_name(why));
    assert_true(why == CAL_FAIL_POOR_COVERAGE || why == CAL_FAIL_TOO_FAST);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sizes_per_plane_mode),
        cmocka_unit_test(points_capped),
        cmocka_unit_test(circle_reference_from_moments),
        cmocka_unit_test(turn_with_hole_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
