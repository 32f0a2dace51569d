/* Issue 10 part 3, the space modes' session memory:
 * - the bytes of struct cal_session each space mode uses while collecting, from sizeof and
 *   offsetof (printed as a table), are at most 1 024;
 * - SPACE_POINTS keeps its points and folds them into the moments at END: the stepped job
 *   gives bit for bit what calib's one-go moments solve gives on accumulators folded here,
 *   point by point, from the same captures (what the session did per POINT before);
 * - the calibration it gives recovers a known distortion (heading against the truth made
 *   here, at attitudes not used for the calibration);
 * - the 25th CAL,POINT is refused ERR,6,POINT_BUFFER_FULL and END still solves on 24. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fake_board.h"
#include "firmware/app.h"
#include "firmware/cal_solve_job.h"

#define PI_D 3.14159265358979323846

#define SPAN(first, last) (offsetof(struct cal_session, last) + sizeof(((struct cal_session *)0)->last) - \
                           offsetof(struct cal_session, first))

static struct fake_board board;
static struct app app;
static uint64_t t_us;

static int setup(void **state)
{
    (void)state;
    fake_board_init(&board);
    app_init(&app, &board.hal);
    t_us = 1000000u;
    return 0;
}

static void send(const char *line)
{
    fake_board_rx_line(&board, line);
}

static void test_collection_state_per_mode(void **state)
{
    (void)state;
    /* Used by every mode: state, mode, expected field and dip; the counters after the
     * capture/job union. */
    const size_t header = offsetof(struct cal_session, capture);
    const size_t counters = SPAN(point_var_sum_ut2, next_progress_us);
    /* SPACE_POINTS: the POINT capture, its kept points and their variance sums, the
     * coverage cells. Not while collecting: acc, rot_acc (SPACE_ROTATION's), and from
     * acc_offset on (written at END). */
    const size_t points = header + sizeof(struct cal_capture) + counters + SPAN(cells, point_acc_var_sum_g2);
    /* SPACE_ROTATION: the moments of every sample, the cells, the last accepted sample;
     * no capture (CAL,POINT is refused). */
    const size_t rotation = header + counters + SPAN(acc, rot_acc) + SPAN(cells, have_last_accepted);
    const size_t output = sizeof(struct cal_session) - offsetof(struct cal_session, result);
    printf("cal_session collection state (bytes, this host):\n");
    printf("  SPACE_POINTS   %zu (capture %zu, %d points %zu, cells %zu)\n", points, sizeof(struct cal_capture),
           CAL_SPACE_POINTS_MAX, sizeof(struct cal_space_points), sizeof(struct cal_direction_cells));
    printf("  SPACE_ROTATION %zu (ellipsoid %zu, rotation moments %zu)\n", rotation, sizeof(struct ellipsoid_acc),
           sizeof(struct cal_rotation_acc));
    printf("  solve time: job %zu (shares the capture's memory), SPACE_POINTS static moments %zu + "
           "ellipsoid %zu + accelerometer offset %zu\n",
           sizeof(struct cal_solve_job), sizeof(struct cal_rotation_acc_static), sizeof(struct ellipsoid_acc),
           sizeof(struct cal_acc_offset_result));
    printf("  output (result, deviation, deck, hz, pending record) %zu; struct cal_session %zu\n", output,
           sizeof(struct cal_session));
    assert_true(points <= 1024u);
    assert_true(rotation <= 1024u);
    /* The static moments are not part of SPACE_POINTS' collection state: after its points. */
    assert_true(offsetof(struct cal_session, rot_static) >= offsetof(struct cal_session, point_acc_var_sum_g2));
}

/* A distortion made here: m = D·b + h with D symmetric (no rotation for the alignment to
 * find), b the Earth field in the board frame; gravity-positive accelerometer g = Cᵀ·(0,0,1). */
static const double D[3][3] = {{1.06, 0.03, -0.02}, {0.03, 0.95, 0.04}, {-0.02, 0.04, 1.01}};
static const double H[3] = {18.0, -11.0, 24.0};
static const double FIELD = 48.0, DIP_DEG = 62.0;

/* Board → level frame (x north, y east, z down) for yaw, pitch, roll (ZYX). */
static void attitude(double yaw_deg, double pitch_deg, double roll_deg, double c_board_to_level[3][3])
{
    double y = yaw_deg * PI_D / 180.0, p = pitch_deg * PI_D / 180.0, r = roll_deg * PI_D / 180.0;
    double cy = cos(y), sy = sin(y), cp = cos(p), sp = sin(p), cr = cos(r), sr = sin(r);
    double rows[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                        {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                        {-sp, cp * sr, cp * cr}};
    memcpy(c_board_to_level, rows, sizeof rows);
}

static void board_vectors(const double c_board_to_level[3][3], double g_board[3], double m_sensor_ut[3])
{
    const double dip = DIP_DEG * PI_D / 180.0;
    const double b_level_ut[3] = {FIELD * cos(dip), 0.0, FIELD * sin(dip)};
    double b_board_ut[3];
    for (int i = 0; i < 3; i++) {
        b_board_ut[i] = c_board_to_level[0][i] * b_level_ut[0] + c_board_to_level[1][i] * b_level_ut[1] +
                        c_board_to_level[2][i] * b_level_ut[2];
        g_board[i] = c_board_to_level[2][i];
    }
    for (int i = 0; i < 3; i++) {
        m_sensor_ut[i] = D[i][0] * b_board_ut[0] + D[i][1] * b_board_ut[1] + D[i][2] * b_board_ut[2] + H[i];
    }
}

/* 1.2 s held at an attitude (with a sub-nT dither: a real sensor never repeats itself),
 * a POINT 0.1 s in. */
static void hold_and_point(double yaw, double pitch, double roll)
{
    double c_board_to_level[3][3], g_board[3], m_sensor_ut[3];
    attitude(yaw, pitch, roll, c_board_to_level);
    board_vectors(c_board_to_level, g_board, m_sensor_ut);
    for (int k = 0; k < 60; k++) {
        double d = 1e-4 * (double)((k * 7) % 5 - 2);
        struct hal_sample s = fake_sample(t_us, m_sensor_ut[0] + d, m_sensor_ut[1] - d, m_sensor_ut[2] + d, g_board[0],
                                          g_board[1], g_board[2]);
        t_us += 20000u;
        fake_board_push_sample(&board, &s);
        if (k == 5) {
            send("$PMCL,CAL,POINT");
        }
        app_poll(&app);
    }
}

/* Points spread over the sphere: 8 headings × 3 tilts (a few SPACE_POINTS sessions take
 * fewer than the cap). */
static void take_points(int n)
{
    for (int i = 0; i < n; i++) {
        double pitch = (i % 3 == 0) ? 0.0 : ((i % 3 == 1) ? 50.0 : -45.0);
        double roll = (i % 4 == 1) ? 60.0 : ((i % 4 == 3) ? -35.0 : 10.0);
        hold_and_point(37.0 * i, pitch, roll);
    }
}

static int end_and_step(void)
{
    send("$PMCL,CAL,END");
    int passes = 0;
    while (strstr(board.tx, "$PMCL,CAL,RESULT") == NULL && passes < 400) {
        double c_board_to_level[3][3], g_board[3], m_sensor_ut[3];
        attitude(0.0, 0.0, 0.0, c_board_to_level);
        board_vectors(c_board_to_level, g_board, m_sensor_ut);
        struct hal_sample s = fake_sample(t_us, m_sensor_ut[0], m_sensor_ut[1], m_sensor_ut[2], g_board[0], g_board[1],
                                          g_board[2]);
        t_us += 20000u;
        fake_board_push_sample(&board, &s);
        app_poll(&app);
        passes++;
    }
    return passes;
}

static void test_points_steps_equal_one_go(void **state)
{
    (void)state;
    send("$PMCL,CAL,START,SPACE_POINTS");
    take_points(20);
    assert_int_equal(app.cal.state, CAL_SESSION_COLLECTING);
    assert_int_equal(app.cal.space_points.n, 20);
    /* The reference: the moments folded per point, as the session did before, then calib's
     * solve in one go. */
    static struct cal_session copy;
    copy = app.cal;
    struct ellipsoid_acc acc;
    static struct cal_rotation_acc_static rot;
    struct cal_acc_offset_acc gravity;
    ellipsoid_acc_init(&acc, copy.expected_field_ut);
    cal_rotation_acc_static_init(&rot, copy.expected_field_ut);
    cal_acc_offset_init(&gravity);
    for (int i = 0; i < copy.space_points.n; i++) {
        assert_int_equal(ellipsoid_acc_add(&acc, copy.space_points.mag_sensor_ut[i]), CAL_OK);
        assert_int_equal(cal_rotation_acc_static_add(&rot, copy.space_points.mag_sensor_ut[i],
                                                     copy.space_points.acc_sensor_g[i]), CAL_OK);
        assert_int_equal(cal_acc_offset_add(&gravity, copy.space_points.acc_sensor_g[i]), 0);
    }
    struct cal_acc_offset_result off;
    cal_acc_offset_solve(&gravity, sqrtf(copy.point_acc_var_sum_g2 / 20.0f), &off);
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    opt.expected_field_ut = copy.expected_field_ut;
    opt.min_points = CAL_SPACE_POINTS_MIN;
    opt.point_noise_ut = sqrtf(copy.point_var_sum_ut2 / 20.0f);
    if (off.status == CAL_ACC_OFFSET_ESTIMATED) {
        opt.acc_offset_g = off.offset_sensor_g;
        opt.acc_offset_std_err_g = off.std_err_g;
    }
    struct cal_result want;
    memset(&want, 0, sizeof want);
    enum cal_reason why = cal_space_solve_moments(&acc, &rot.h, &opt, cal_direction_cells_pct(&copy.cells), &want);
    assert_int_equal(why, CAL_OK);

    fake_board_tx_clear(&board);
    int passes = end_and_step();
    assert_true(passes > 8);                              /* the fold and the solve were stepped */
    assert_int_equal(app.cal.state, CAL_SESSION_SOLVED);
    assert_int_equal(app.cal.result.quality.reason, CAL_OK);
    assert_memory_equal(&app.cal.result.params, &want.params, sizeof want.params);
    assert_memory_equal(&app.cal.result.quality, &want.quality, sizeof want.quality);
    assert_memory_equal(&app.cal.acc_offset, &off, sizeof off);
    assert_int_equal(app.cal.acc.count, 20);
    assert_int_equal(app.cal.rot_static.h.count, 20);
}

/* Heading error of the result (sensor frame = board frame here) at attitudes not used by
 * the calibration, against the level-frame truth: the corrected field taken to the level
 * frame by the true attitude points north. */
static double worst_heading_error_deg(const struct onsite_params *p)
{
    double worst = 0.0;
    for (int k = 0; k < 36; k++) {
        double c_board_to_level[3][3], g_board[3], m_sensor_ut[3];
        attitude(10.0 * k + 5.0, (k % 5 - 2) * 25.0, (k % 7 - 3) * 18.0, c_board_to_level);
        board_vectors(c_board_to_level, g_board, m_sensor_ut);
        vec3f_t mc = onsite_apply(p, vec3f((float)m_sensor_ut[0], (float)m_sensor_ut[1], (float)m_sensor_ut[2]));
        const double v_sensor_ut[3] = {mc.x, mc.y, mc.z};
        double north = c_board_to_level[0][0] * v_sensor_ut[0] + c_board_to_level[0][1] * v_sensor_ut[1] +
                       c_board_to_level[0][2] * v_sensor_ut[2];
        double east = c_board_to_level[1][0] * v_sensor_ut[0] + c_board_to_level[1][1] * v_sensor_ut[1] +
                      c_board_to_level[1][2] * v_sensor_ut[2];
        worst = fmax(worst, fabs(atan2(east, north)) * 180.0 / PI_D);
    }
    return worst;
}

static void test_points_recover_known_distortion(void **state)
{
    (void)state;
    /* Uncorrected, the hard iron alone is degrees. */
    struct onsite_params none;
    onsite_params_identity(&none);
    assert_true(worst_heading_error_deg(&none) > 10.0);
    send("$PMCL,CAL,START,SPACE_POINTS");
    take_points(14);
    end_and_step();
    assert_int_equal(app.cal.result.quality.reason, CAL_OK);
    assert_int_equal(app.cal.result.quality.points_used, 14);
    const float hv[3] = {app.cal.result.hard_iron_ut.x, app.cal.result.hard_iron_ut.y, app.cal.result.hard_iron_ut.z};
    for (int i = 0; i < 3; i++) {
        assert_true(fabs(hv[i] - H[i]) < 0.01);
    }
    double err = worst_heading_error_deg(&app.cal.result.params);
    printf("SPACE_POINTS 14, known distortion: worst heading error %.4f deg\n", err);
    assert_true(err < 0.01);
}

static void test_point_cap(void **state)
{
    (void)state;
    send("$PMCL,CAL,START,SPACE_POINTS");
    take_points(CAL_SPACE_POINTS_MAX);
    assert_int_equal(app.cal.space_points.n, CAL_SPACE_POINTS_MAX);
    assert_non_null(strstr(board.tx, "$PMCL,CAL,POINT,24,"));
    fake_board_tx_clear(&board);
    send("$PMCL,CAL,POINT");
    app_poll(&app);
    assert_non_null(strstr(board.tx, "$PMCL,ERR,6,POINT_BUFFER_FULL"));
    assert_int_equal(app.cal.state, CAL_SESSION_COLLECTING);
    fake_board_tx_clear(&board);
    end_and_step();
    assert_int_equal(app.cal.result.quality.reason, CAL_OK);
    assert_int_equal(app.cal.result.quality.points_used, CAL_SPACE_POINTS_MAX);
    assert_true(worst_heading_error_deg(&app.cal.result.params) < 0.01);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_collection_state_per_mode),
        cmocka_unit_test_setup(test_points_steps_equal_one_go, setup),
        cmocka_unit_test_setup(test_points_recover_known_distortion, setup),
        cmocka_unit_test_setup(test_point_cap, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
