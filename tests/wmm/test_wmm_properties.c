/*
 * test_wmm_properties.c - wmm_evaluate() behaviour that the NOAA table does not cover:
 * the date line, the poles, input rejection, the date window and the H zones.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "calib/wmm.h"
#include "wmm_test_data.h"

#define HIGHPREC_PATH WMM_TEST_DATA_DIR "/WMM2025_TEST_VALUES_100pt_HIGHPREC.txt"

static double angle_diff_deg(double a, double b)
{
    double d = fmod(a - b, 360.0);
    if (d > 180.0) {
        d -= 360.0;
    } else if (d < -180.0) {
        d += 360.0;
    }
    return d;
}

static struct wmm_result eval_ok(float lat, float lon, float alt_m, float year)
{
    struct wmm_result r;
    assert_int_equal(wmm_evaluate(lat, lon, alt_m, year, &r), WMM_OK);
    return r;
}

static int all_finite(const struct wmm_result *r)
{
    return isfinite(r->decl_deg) && isfinite(r->incl_deg) && isfinite(r->f_nt) &&
           isfinite(r->h_nt) && isfinite(r->x_nt) && isfinite(r->y_nt) && isfinite(r->z_nt);
}

/* Crossing the date line is as smooth as any other 0.002 deg step: the jump from 179.999 to
 * -179.999 matches the step from 179.997 to 179.999 to well below 1 nT. */
static void test_date_line_continuity(void **state)
{
    (void)state;
    const float lats[] = {0.0f, 45.0f, -60.0f, 80.0f, -89.0f};
    for (size_t i = 0; i < sizeof lats / sizeof lats[0]; i++) {
        const struct wmm_result west = eval_ok(lats[i], 179.997f, 0.0f, 2026.0f);
        const struct wmm_result mid = eval_ok(lats[i], 179.999f, 0.0f, 2026.0f);
        const struct wmm_result east = eval_ok(lats[i], -179.999f, 0.0f, 2026.0f);
        const double step[3] = {mid.x_nt - west.x_nt, mid.y_nt - west.y_nt, mid.z_nt - west.z_nt};
        const double seam[3] = {east.x_nt - mid.x_nt, east.y_nt - mid.y_nt, east.z_nt - mid.z_nt};
        for (int k = 0; k < 3; k++) {
            assert_true(fabs(seam[k]) < 5.0);
            assert_true(fabs(seam[k] - step[k]) < 0.2);
        }
        assert_true(fabs(angle_diff_deg(east.decl_deg, mid.decl_deg)) < 0.01);
    }
}

static void test_plus_and_minus_180_identical(void **state)
{
    (void)state;
    const float lats[] = {-90.0f, -45.5f, 0.0f, 12.25f, 89.0f, 90.0f};
    for (size_t i = 0; i < sizeof lats / sizeof lats[0]; i++) {
        struct wmm_result plus, minus;
        memset(&plus, 0, sizeof plus);
        memset(&minus, 0, sizeof minus);
        assert_int_equal(wmm_evaluate(lats[i], 180.0f, 1234.0f, 2027.0f, &plus), WMM_OK);
        assert_int_equal(wmm_evaluate(lats[i], -180.0f, 1234.0f, 2027.0f, &minus), WMM_OK);
        assert_memory_equal(&plus, &minus, sizeof plus);
    }
}

/* At a pole the result is the limit along the meridian lon: it must be finite, agree with a
 * point 11 m away on that meridian, and the horizontal vector must be fixed in space, so D
 * turns with the meridian: D(lon) = D(0) + lon at the north pole, D(0) - lon at the south. */
static void test_poles(void **state)
{
    (void)state;
    const float pole_lats[] = {90.0f, -90.0f};
    const float near_lats[] = {89.9999f, -89.9999f};
    const double turn[] = {1.0, -1.0};
    const float lons[] = {-180.0f, -121.0f, -45.0f, 0.0f, 30.0f, 90.0f, 179.0f};
    for (int p = 0; p < 2; p++) {
        const struct wmm_result ref = eval_ok(pole_lats[p], 0.0f, 0.0f, 2025.5f);
        for (size_t i = 0; i < sizeof lons / sizeof lons[0]; i++) {
            const struct wmm_result at_pole = eval_ok(pole_lats[p], lons[i], 0.0f, 2025.5f);
            const struct wmm_result near = eval_ok(near_lats[p], lons[i], 0.0f, 2025.5f);
            assert_true(all_finite(&at_pole));
            assert_true(fabs(at_pole.x_nt - near.x_nt) < 0.5);
            assert_true(fabs(at_pole.y_nt - near.y_nt) < 0.5);
            assert_true(fabs(at_pole.z_nt - near.z_nt) < 0.5);
            assert_true(fabs(angle_diff_deg(at_pole.decl_deg, near.decl_deg)) < 0.01);
            assert_true(fabs(at_pole.h_nt - ref.h_nt) < 0.05);
            assert_true(fabs(at_pole.z_nt - ref.z_nt) < 0.05);
            const double expected_d = ref.decl_deg + turn[p] * lons[i];
            assert_true(fabs(angle_diff_deg(at_pole.decl_deg, expected_d)) < 0.01);
        }
    }
}

static void test_rejects_bad_inputs(void **state)
{
    (void)state;
    const struct {
        float lat, lon, alt_m, year;
    } bad[] = {
        {NAN, 0.0f, 0.0f, 2026.0f},       {0.0f, NAN, 0.0f, 2026.0f},
        {0.0f, 0.0f, NAN, 2026.0f},       {0.0f, 0.0f, 0.0f, NAN},
        {INFINITY, 0.0f, 0.0f, 2026.0f},  {0.0f, -INFINITY, 0.0f, 2026.0f},
        {0.0f, 0.0f, INFINITY, 2026.0f},  {0.0f, 0.0f, 0.0f, INFINITY},
        {90.001f, 0.0f, 0.0f, 2026.0f},   {-90.001f, 0.0f, 0.0f, 2026.0f},
        {0.0f, 180.001f, 0.0f, 2026.0f},  {0.0f, -180.001f, 0.0f, 2026.0f},
        {0.0f, 240.0f, 0.0f, 2026.0f},    {0.0f, 0.0f, -1000.1f, 2026.0f},
        {0.0f, 0.0f, 850000.1f, 2026.0f}, {0.0f, 0.0f, 0.0f, 1899.99f},
        {0.0f, 0.0f, 0.0f, 2101.0f},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        struct wmm_result out, untouched;
        memset(&out, 0xA5, sizeof out);
        memcpy(&untouched, &out, sizeof out);
        assert_int_equal(wmm_evaluate(bad[i].lat, bad[i].lon, bad[i].alt_m, bad[i].year, &out),
                         WMM_ERR_INPUT);
        assert_memory_equal(&out, &untouched, sizeof out);
    }
    assert_int_equal(wmm_evaluate(0.0f, 0.0f, 0.0f, 2026.0f, NULL), WMM_ERR_INPUT);
}

static void test_accepts_range_edges(void **state)
{
    (void)state;
    struct wmm_result r;
    assert_int_equal(wmm_evaluate(90.0f, 180.0f, -1000.0f, 2025.0f, &r), WMM_OK);
    assert_true(all_finite(&r));
    assert_int_equal(wmm_evaluate(-90.0f, -180.0f, 850000.0f, 2029.999f, &r), WMM_OK);
    assert_true(all_finite(&r));
    /* Higher up the field is weaker (dipole ~ 1/r^3): at 850 km F is about 0.69 of its
     * value at the surface below. */
    const struct wmm_result ground = eval_ok(30.0f, 30.0f, 0.0f, 2026.0f);
    const struct wmm_result orbit = eval_ok(30.0f, 30.0f, 850000.0f, 2026.0f);
    const double ratio = orbit.f_nt / ground.f_nt;
    assert_true(ratio > 0.64 && ratio < 0.74);
}

static void test_date_window_warning(void **state)
{
    (void)state;
    struct wmm_result inside, before, after;
    assert_int_equal(wmm_evaluate(45.0f, 10.0f, 0.0f, 2025.0f, &inside), WMM_OK);
    assert_int_equal(wmm_evaluate(45.0f, 10.0f, 0.0f, 2029.999f, &inside), WMM_OK);
    assert_int_equal(wmm_evaluate(45.0f, 10.0f, 0.0f, 2024.999f, &before),
                     WMM_WARN_DATE_OUTSIDE_MODEL);
    assert_int_equal(wmm_evaluate(45.0f, 10.0f, 0.0f, 2030.0f, &after),
                     WMM_WARN_DATE_OUTSIDE_MODEL);
    assert_true(all_finite(&before));
    assert_true(all_finite(&after));
    /* Still the linear model: 2030.0 continues smoothly from 2029.999. */
    assert_true(fabs(after.x_nt - inside.x_nt) < 1.0);
    assert_true(fabs(after.z_nt - inside.z_nt) < 1.0);
    assert_int_equal(wmm_evaluate(45.0f, 10.0f, 0.0f, 1900.0f, &before),
                     WMM_WARN_DATE_OUTSIDE_MODEL);
    assert_true(all_finite(&before));
}

/* Zones from H as NOAA gives it in the 100-point file: that file has points near the north
 * magnetic pole (e.g. 89N 121W, H = 1504 nT: blackout; 80N 96W, H = 2164 nT: caution). */
static void test_zones_flagged(void **state)
{
    (void)state;
    struct wmm_test_row rows[WMM_TEST_MAX_ROWS];
    const int n = wmm_read_highprec_values(HIGHPREC_PATH, rows, WMM_TEST_MAX_ROWS);
    assert_int_equal(n, 100);
    int seen[3] = {0, 0, 0};
    for (int i = 0; i < n; i++) {
        const struct wmm_test_row *r = &rows[i];
        if (fabs(r->h_nt - 2000.0) < 1.0 || fabs(r->h_nt - 6000.0) < 1.0) {
            continue; /* too close to a threshold to decide from the table */
        }
        const enum wmm_zone expected = r->h_nt < 2000.0   ? WMM_ZONE_BLACKOUT
                                       : r->h_nt < 6000.0 ? WMM_ZONE_CAUTION
                                                          : WMM_ZONE_NORMAL;
        struct wmm_result out;
        assert_int_equal(wmm_evaluate((float)r->lat_deg, (float)r->lon_deg,
                                      (float)(r->alt_km * 1000.0), (float)r->decimal_year, &out),
                         WMM_OK);
        assert_int_equal(out.zone, expected);
        seen[expected]++;
    }
    assert_true(seen[WMM_ZONE_NORMAL] > 0);
    assert_true(seen[WMM_ZONE_CAUTION] > 0);
    assert_true(seen[WMM_ZONE_BLACKOUT] > 0);

    const struct wmm_result blackout = eval_ok(89.0f, -121.0f, 28000.0f, 2025.0f);
    assert_int_equal(blackout.zone, WMM_ZONE_BLACKOUT);
    assert_true(blackout.h_nt < 2000.0f);
}

static void test_magnetic_to_true(void **state)
{
    (void)state;
    assert_float_equal(wmm_magnetic_to_true_deg(350.0f, 15.0f), 5.0f, 1e-4f);
    assert_float_equal(wmm_magnetic_to_true_deg(10.0f, -15.0f), 355.0f, 1e-4f);
    assert_float_equal(wmm_magnetic_to_true_deg(123.0f, 0.0f), 123.0f, 1e-4f);
    assert_float_equal(wmm_magnetic_to_true_deg(0.0f, -180.0f), 180.0f, 1e-4f);
    const float tiny = wmm_magnetic_to_true_deg(0.0f, -1e-6f);
    assert_true(tiny >= 0.0f && tiny < 360.0f);
    assert_true(isnan(wmm_magnetic_to_true_deg(NAN, 1.0f)));
    /* With the model: magnetic north at Sydney-ish (D about +12.9 E) is about 12.9 true. */
    const struct wmm_result r = eval_ok(-33.9f, 151.2f, 0.0f, 2026.0f);
    assert_true(r.decl_deg > 12.0f && r.decl_deg < 14.0f);
    assert_float_equal(wmm_magnetic_to_true_deg(0.0f, r.decl_deg), r.decl_deg, 1e-4f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_date_line_continuity),
        cmocka_unit_test(test_plus_and_minus_180_identical),
        cmocka_unit_test(test_poles),
        cmocka_unit_test(test_rejects_bad_inputs),
        cmocka_unit_test(test_accepts_range_edges),
        cmocka_unit_test(test_date_window_warning),
        cmocka_unit_test(test_zones_flagged),
        cmocka_unit_test(test_magnetic_to_true),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
