/*
 * Issue 10 part 5: the on-site accelerometer offset — its estimate from static points
 * (cal_acc_offset.h, against offsets the test puts in), its stage in the correction chain
 * (compass_correct*, against vectors worked out here), and the on-site record's version 2
 * with the migration of a version-1 byte image assembled field by field in this test.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "calib/cal_acc_offset.h"
#include "calib/compass_model.h"
#include "fake_board.h"
#include "firmware/app.h"
#include "firmware/onsite_record_load.h"
#include "firmware/param_store.h"

static struct fake_board board;
static struct app app;

static unsigned long long lcg = 777;
static float uniform(void) /* [-1, 1) */
{
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return (float)((double)(lcg >> 11) / 9007199254740992.0 * 2.0 - 1.0);
}

/* Gravity of a board at pitch p, roll r (deg), sensor frame, gravity-positive (ICD). */
static vec3f_t gravity_at(float pitch_deg, float roll_deg)
{
    float p = pitch_deg * 0.017453292f, r = roll_deg * 0.017453292f;
    return vec3f(-sinf(p), cosf(p) * sinf(r), cosf(p) * cosf(r));
}

/* The twelve calibration attitudes of tests/replay/scenarios/space12_eval.scn. */
static const float attitudes[12][2] = {{0, 0},     {0, 20},   {-20, 0}, {20, -20}, {50, 10},  {-50, -10},
                                       {10, 60},   {-10, -60}, {35, 120}, {-35, -120}, {70, 40}, {-70, -40}};

static void fold(struct cal_acc_offset_acc *acc, vec3f_t offset, float noise_g, int level_only)
{
    cal_acc_offset_init(acc);
    for (int i = 0; i < 12; i++) {
        vec3f_t g = level_only ? gravity_at(0.0f, 0.0f) : gravity_at(attitudes[i][0], attitudes[i][1]);
        vec3f_t a = vec3f_add(g, offset);
        a = vec3f_add(a, vec3f(noise_g * uniform(), noise_g * uniform(), noise_g * uniform()));
        assert_int_equal(cal_acc_offset_add(acc, a), 0);
    }
}

static void test_offset_recovered_from_varied_points(void **state)
{
    (void)state;
    const vec3f_t truth[3] = {vec3f(-0.0008f, 0.0006f, -0.0005f), vec3f(0.003f, -0.002f, 0.0015f),
                              vec3f(0.0f, 0.0f, 0.0f)};
    for (int k = 0; k < 3; k++) {
        struct cal_acc_offset_acc acc;
        struct cal_acc_offset_result res;
        fold(&acc, truth[k], 0.0f, 0);
        cal_acc_offset_solve(&acc, 0.0f, &res);
        assert_int_equal(res.status, CAL_ACC_OFFSET_ESTIMATED);
        assert_true(fabsf(res.offset_sensor_g.x - truth[k].x) < 2e-6f);
        assert_true(fabsf(res.offset_sensor_g.y - truth[k].y) < 2e-6f);
        assert_true(fabsf(res.offset_sensor_g.z - truth[k].z) < 2e-6f);
        assert_true(res.span > CAL_ACC_OFFSET_MIN_SPAN);
        assert_true(res.residual_rms_g < 2e-6f);
    }
    /* 30 µg of noise per point: within a few standard errors, and the error reported. */
    struct cal_acc_offset_acc acc;
    struct cal_acc_offset_result res;
    fold(&acc, truth[0], 3e-5f, 0);
    cal_acc_offset_solve(&acc, 1.7e-5f, &res);
    assert_int_equal(res.status, CAL_ACC_OFFSET_ESTIMATED);
    assert_true(res.std_err_g > 5e-6f && res.std_err_g < 1e-4f);
    assert_true(vec3f_norm(vec3f_sub(res.offset_sensor_g, truth[0])) < 4.0f * res.std_err_g);
}

static void test_offset_not_estimated_when_geometry_or_data_forbid(void **state)
{
    (void)state;
    struct cal_acc_offset_acc acc;
    struct cal_acc_offset_result res;
    /* All level: only the vertical offset is seen; not estimated, and zero. */
    fold(&acc, vec3f(0.001f, 0.001f, 0.001f), 1e-5f, 1);
    cal_acc_offset_solve(&acc, 0.0f, &res);
    assert_int_equal(res.status, CAL_ACC_OFFSET_NARROW);
    assert_true(res.offset_sensor_g.x == 0.0f && res.offset_sensor_g.y == 0.0f && res.offset_sensor_g.z == 0.0f);
    /* Too few points. */
    cal_acc_offset_init(&acc);
    for (int i = 0; i < CAL_ACC_OFFSET_MIN_POINTS - 1; i++) {
        cal_acc_offset_add(&acc, gravity_at(attitudes[i + 4][0], attitudes[i + 4][1]));
    }
    cal_acc_offset_solve(&acc, 0.0f, &res);
    assert_int_equal(res.status, CAL_ACC_OFFSET_TOO_FEW);
    /* 30 mg is no factory remnant. */
    fold(&acc, vec3f(0.03f, 0.0f, 0.0f), 0.0f, 0);
    cal_acc_offset_solve(&acc, 0.0f, &res);
    assert_int_equal(res.status, CAL_ACC_OFFSET_IMPLAUSIBLE);
    /* A noisy accelerometer (0.7 mg per point): the estimate is too uncertain to use. */
    fold(&acc, vec3f(0.0f, 0.0f, 0.0f), 1.2e-3f, 0);
    cal_acc_offset_solve(&acc, 7e-4f, &res);
    assert_int_equal(res.status, CAL_ACC_OFFSET_UNCERTAIN);
    /* Garbage is not folded. */
    assert_int_equal(cal_acc_offset_add(&acc, vec3f(NAN, 0.0f, 1.0f)), -1);
    assert_int_equal(cal_acc_offset_add(&acc, vec3f(0.0f, 0.0f, 3.0f)), -1);
}

/* The stage: acc_onsite = acc_factory − b (sensor frame), then the mounting; pitch from it. */
static void test_correction_stage(void **state)
{
    (void)state;
    struct compass_model m;
    compass_model_nominal(&m);
    m.R_carrier_sensor = mat3f_identity();
    m.R_carrier_sensor.m[0][0] = 0.0f, m.R_carrier_sensor.m[0][1] = 1.0f; /* carrier x = sensor y */
    m.R_carrier_sensor.m[1][0] = -1.0f, m.R_carrier_sensor.m[1][1] = 0.0f;
    m.acc_offset_onsite_sensor_g = vec3f(0.0f, 0.01f, 0.0f);
    struct compass_reading r;
    const vec3f_t acc_sensor = vec3f(0.0f, 0.01f, 1.0f); /* level board reading +10 mg on y */
    compass_correct_from_sensor(&m, vec3f(20.0f, 0.0f, 40.0f), acc_sensor, COMPASS_MAG_VALID | COMPASS_ACC_VALID, &r);
    assert_true(r.acc_sensor_g.y == 0.01f);
    assert_true(fabsf(r.acc_onsite_sensor_g.y) < 1e-7f);
    assert_true(fabsf(r.acc_carrier_g.x) < 1e-7f && fabsf(r.acc_carrier_g.z - 1.0f) < 1e-7f);
    assert_true(fabsf(r.att.pitch_deg) < 1e-4f && fabsf(r.att.roll_deg) < 1e-4f);
    /* Without the stage the same reading is 0.573° off level (atan 0.01). */
    compass_correct_uncalibrated(&m, vec3f(20.0f, 0.0f, 40.0f), acc_sensor, COMPASS_MAG_VALID | COMPASS_ACC_VALID, &r);
    float tilt = fmaxf(fabsf(r.att.pitch_deg), fabsf(r.att.roll_deg));
    assert_true(fabsf(tilt - 0.5729f) < 2e-3f);
}

/* ---- the on-site record, version 2 and the version-1 migration ---- */

static void put_f32(uint8_t *b, size_t off, float v) { memcpy(b + off, &v, 4); }

/* The version-1 layout as stored before issue 10 part 5, field by field: A (9 floats, row
 * by row), c (3), field, dip, deviation (5), predicted error, points (u32), mode,
 * has_deviation, rotation_observed, level_only. */
static void v1_image(uint8_t img[88])
{
    memset(img, 0, 88);
    const float a[9] = {1.03f, 0.02f, 0.0f, 0.0f, 0.98f, 0.0f, 0.0f, 0.0f, 1.0f};
    for (int i = 0; i < 9; i++) {
        put_f32(img, (size_t)(4 * i), a[i]);
    }
    put_f32(img, 36, 5.0f), put_f32(img, 40, -3.0f), put_f32(img, 44, 2.0f);
    put_f32(img, 48, 48.0f);
    put_f32(img, 52, 62.0f);
    put_f32(img, 76, 0.4f);
    uint32_t points = 18;
    memcpy(img + 80, &points, 4);
    img[84] = 3; /* SPACE_POINTS */
    img[86] = 1; /* rotation observed */
}

static void test_version1_record_migrates(void **state)
{
    (void)state;
    fake_board_init(&board);
    uint8_t img[88];
    v1_image(img);
    assert_int_equal(param_store_save(&board.hal, PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, 1u, img, sizeof img), HAL_OK);
    board.sample_count = 0;
    app_init(&app, &board.hal);
    assert_int_equal(app.onsite_status, PARAM_LOADED);
    assert_int_equal(app.onsite.mode, ONSITE_SPACE_POINTS);
    assert_true(app.onsite.params.a.m[0][0] == 1.03f && app.onsite.params.a.m[0][1] == 0.02f &&
                app.onsite.params.a.m[1][1] == 0.98f);
    assert_true(app.onsite.params.c.x == 5.0f && app.onsite.params.c.y == -3.0f && app.onsite.params.c.z == 2.0f);
    assert_true(app.onsite.field_ut == 48.0f && app.onsite.dip_deg == 62.0f && app.onsite.points == 18u);
    assert_int_equal(app.onsite.rotation_observed, 1);
    assert_int_equal(app.onsite.acc_offset_estimated, 0);
    assert_true(app.onsite.acc_offset_g[0] == 0.0f && app.onsite.acc_offset_g[1] == 0.0f &&
                app.onsite.acc_offset_g[2] == 0.0f);
    assert_true(app.model.acc_offset_onsite_sensor_g.x == 0.0f && app.model.onsite_sensor.c.x == 5.0f);
    /* A damaged version-1 record is still refused. */
    img[84] = 9;
    fake_board_init(&board);
    assert_int_equal(param_store_save(&board.hal, PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, 1u, img, sizeof img), HAL_OK);
    struct onsite_record r;
    assert_int_equal(onsite_record_load(&board.hal, &r), PARAM_CORRUPT);
}

static struct onsite_record space_record_with_offset(void)
{
    struct onsite_record r;
    onsite_record_none(&r);
    r.mode = ONSITE_SPACE_POINTS;
    r.params.c = vec3f(5.0f, -3.0f, 2.0f);
    r.field_ut = 48.0f;
    r.dip_deg = 62.0f;
    r.predicted_error_deg = 0.1f;
    r.points = 12;
    r.acc_offset_g[0] = -0.0008f, r.acc_offset_g[1] = 0.0006f, r.acc_offset_g[2] = -0.0005f;
    r.acc_offset_estimated = 1;
    return r;
}

static enum param_load_status load_v2(const struct onsite_record *r)
{
    fake_board_init(&board);
    assert_int_equal(param_store_save(&board.hal, PARAM_AREA_ONSITE, ONSITE_RECORD_KIND, ONSITE_RECORD_VERSION, r,
                                      sizeof *r),
                     HAL_OK);
    struct onsite_record out;
    return onsite_record_load(&board.hal, &out);
}

static void test_version2_record_checks_the_offset(void **state)
{
    (void)state;
    struct onsite_record r = space_record_with_offset();
    assert_int_equal(load_v2(&r), PARAM_LOADED);
    board.sample_count = 0;
    app_init(&app, &board.hal);
    assert_true(app.model.acc_offset_onsite_sensor_g.x == -0.0008f && app.model.acc_offset_onsite_sensor_g.z == -0.0005f);
    r = space_record_with_offset(), r.acc_offset_g[1] = 0.05f;
    assert_int_equal(load_v2(&r), PARAM_CORRUPT);
    r = space_record_with_offset(), r.acc_offset_g[1] = NAN;
    assert_int_equal(load_v2(&r), PARAM_CORRUPT);
    r = space_record_with_offset(), r.acc_offset_estimated = 0; /* an offset not estimated */
    assert_int_equal(load_v2(&r), PARAM_CORRUPT);
    r = space_record_with_offset(), r.acc_offset_estimated = 2;
    assert_int_equal(load_v2(&r), PARAM_CORRUPT);
    r = space_record_with_offset(), r.mode = ONSITE_SPACE_ROTATION; /* only SPACE_POINTS estimates it */
    assert_int_equal(load_v2(&r), PARAM_CORRUPT);
    onsite_record_none(&r);
    assert_int_equal(load_v2(&r), PARAM_LOADED);
    r.acc_offset_g[0] = 0.001f;
    assert_int_equal(load_v2(&r), PARAM_CORRUPT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_offset_recovered_from_varied_points),
        cmocka_unit_test(test_offset_not_estimated_when_geometry_or_data_forbid),
        cmocka_unit_test(test_correction_stage),
        cmocka_unit_test(test_version1_record_migrates),
        cmocka_unit_test(test_version2_record_checks_the_offset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
