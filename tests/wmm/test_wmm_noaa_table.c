/*
 * test_wmm_noaa_table.c - wmm_evaluate() (float32) against NOAA's official WMM2025 test
 * values, read at test time from data/wmm/.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>

#include "calib/wmm.h"
#include "wmm_test_data.h"

#ifndef WMM_TEST_DATA_DIR
#error "WMM_TEST_DATA_DIR must point at data/wmm"
#endif

#define TEST_VALUES_PATH WMM_TEST_DATA_DIR "/WMM2025_TEST_VALUES.txt"
#define HIGHPREC_PATH WMM_TEST_DATA_DIR "/WMM2025_TEST_VALUES_100pt_HIGHPREC.txt"

/* Requirement (issue 4): within 0.01 deg and 1 nT of NOAA's table (printed to 0.01 deg and
 * 0.1 nT, so the table's own rounding is up to 0.005 deg / 0.05 nT of that). */
#define TABLE_ANGLE_TOL_DEG 0.01
#define TABLE_FIELD_TOL_NT 1.0

/* High-precision file: components are printed to 1e-6 nT, so this is our float32 error
 * alone (measured max 0.04 nT, docs/wmm.md). D and I there are printed to 0.01 deg only:
 * against those the tolerance is the rounding 0.005 plus 0.001; against the angles
 * recomputed from the file's own components it is 0.001 deg. */
#define HIGHPREC_FIELD_TOL_NT 0.1
#define HIGHPREC_PRINTED_ANGLE_TOL_DEG 0.006
#define HIGHPREC_ANGLE_TOL_DEG 0.001
/* Linear secular variation: the change over 1 yr is the rate, up to 2 x our field error. */
#define SV_TOL_NT_PER_YR 0.1
/* Over the table's 2.5 yr step the rates (printed to 0.1 nT/yr) also carry 0.05 rounding. */
#define TABLE_SV_TOL_NT_PER_YR 0.1

#define RAD_TO_DEG (180.0 / 3.14159265358979323846)

static double angle_diff_deg(double a, double b)
{
    double d = fmod(a - b, 360.0);
    if (d > 180.0) {
        d -= 360.0;
    } else if (d < -180.0) {
        d += 360.0;
    }
    return fabs(d);
}

static int evaluate_row(const struct wmm_test_row *row, double decimal_year,
                        struct wmm_result *out)
{
    return wmm_evaluate((float)row->lat_deg, (float)wmm_test_wrap_lon(row->lon_deg),
                        (float)(row->alt_km * 1000.0), (float)decimal_year, out);
}

static void assert_near(double actual, double expected, double tol, const char *what, int row)
{
    if (!(fabs(actual - expected) <= tol)) {
        fail_msg("row %d %s: got %.6f expected %.6f (tol %.4f)", row, what, actual, expected, tol);
    }
}

static void test_official_12_rows(void **state)
{
    (void)state;
    struct wmm_test_row rows[WMM_TEST_MAX_ROWS];
    const int n = wmm_read_test_values(TEST_VALUES_PATH, rows, WMM_TEST_MAX_ROWS);
    assert_int_equal(n, 12);

    double max_nt = 0.0, max_deg = 0.0;
    for (int i = 0; i < n; i++) {
        const struct wmm_test_row *r = &rows[i];
        struct wmm_result out;
        assert_int_equal(evaluate_row(r, r->decimal_year, &out), WMM_OK);
        assert_near(out.x_nt, r->x_nt, TABLE_FIELD_TOL_NT, "X", i + 1);
        assert_near(out.y_nt, r->y_nt, TABLE_FIELD_TOL_NT, "Y", i + 1);
        assert_near(out.z_nt, r->z_nt, TABLE_FIELD_TOL_NT, "Z", i + 1);
        assert_near(out.h_nt, r->h_nt, TABLE_FIELD_TOL_NT, "H", i + 1);
        assert_near(out.f_nt, r->f_nt, TABLE_FIELD_TOL_NT, "F", i + 1);
        assert_near(out.incl_deg, r->incl_deg, TABLE_ANGLE_TOL_DEG, "I", i + 1);
        if (!(angle_diff_deg(out.decl_deg, r->decl_deg) <= TABLE_ANGLE_TOL_DEG)) {
            fail_msg("row %d D: got %.4f expected %.2f", i + 1, (double)out.decl_deg, r->decl_deg);
        }
        const double d_nt[] = {out.x_nt - r->x_nt, out.y_nt - r->y_nt, out.z_nt - r->z_nt,
                               out.h_nt - r->h_nt, out.f_nt - r->f_nt};
        for (size_t k = 0; k < sizeof d_nt / sizeof d_nt[0]; k++) {
            max_nt = fmax(max_nt, fabs(d_nt[k]));
        }
        max_deg = fmax(max_deg, fabs(out.incl_deg - r->incl_deg));
        max_deg = fmax(max_deg, angle_diff_deg(out.decl_deg, r->decl_deg));
    }
    print_message("12-row table: max |dXYZHF| = %.3f nT, max |dD|,|dI| = %.4f deg\n", max_nt,
                  max_deg);
}

/* The table's 2027.5 rows against its 2025.0 rows at the same place: the model is linear in
 * time, so (field(2027.5) - field(2025.0)) / 2.5 must equal the table's Xdot, Ydot, Zdot. */
static void test_secular_variation_2027_5(void **state)
{
    (void)state;
    struct wmm_test_row rows[WMM_TEST_MAX_ROWS];
    const int n = wmm_read_test_values(TEST_VALUES_PATH, rows, WMM_TEST_MAX_ROWS);
    assert_int_equal(n, 12);

    int pairs = 0;
    for (int i = 0; i < n; i++) {
        if (rows[i].decimal_year != 2027.5) {
            continue;
        }
        for (int j = 0; j < n; j++) {
            const struct wmm_test_row *a = &rows[j], *b = &rows[i];
            if (a->decimal_year != 2025.0 || a->lat_deg != b->lat_deg ||
                a->lon_deg != b->lon_deg || a->alt_km != b->alt_km) {
                continue;
            }
            struct wmm_result at_2025, at_2027_5;
            assert_int_equal(evaluate_row(a, 2025.0, &at_2025), WMM_OK);
            assert_int_equal(evaluate_row(b, 2027.5, &at_2027_5), WMM_OK);
            assert_near((at_2027_5.x_nt - at_2025.x_nt) / 2.5, b->xdot_nt_per_yr,
                        TABLE_SV_TOL_NT_PER_YR, "Xdot", i + 1);
            assert_near((at_2027_5.y_nt - at_2025.y_nt) / 2.5, b->ydot_nt_per_yr,
                        TABLE_SV_TOL_NT_PER_YR, "Ydot", i + 1);
            assert_near((at_2027_5.z_nt - at_2025.z_nt) / 2.5, b->zdot_nt_per_yr,
                        TABLE_SV_TOL_NT_PER_YR, "Zdot", i + 1);
            pairs++;
        }
    }
    assert_int_equal(pairs, 6);
}

static void test_highprec_100_points(void **state)
{
    (void)state;
    struct wmm_test_row rows[WMM_TEST_MAX_ROWS];
    const int n = wmm_read_highprec_values(HIGHPREC_PATH, rows, WMM_TEST_MAX_ROWS);
    assert_int_equal(n, 100);

    double max_nt = 0.0, max_printed_deg = 0.0, max_deg = 0.0, max_sv = 0.0;
    for (int i = 0; i < n; i++) {
        const struct wmm_test_row *r = &rows[i];
        struct wmm_result out;
        assert_int_equal(evaluate_row(r, r->decimal_year, &out), WMM_OK);
        assert_near(out.x_nt, r->x_nt, HIGHPREC_FIELD_TOL_NT, "X", i + 1);
        assert_near(out.y_nt, r->y_nt, HIGHPREC_FIELD_TOL_NT, "Y", i + 1);
        assert_near(out.z_nt, r->z_nt, HIGHPREC_FIELD_TOL_NT, "Z", i + 1);
        assert_near(out.h_nt, r->h_nt, HIGHPREC_FIELD_TOL_NT, "H", i + 1);
        assert_near(out.f_nt, r->f_nt, HIGHPREC_FIELD_TOL_NT, "F", i + 1);

        const double d_printed = angle_diff_deg(out.decl_deg, r->decl_deg);
        const double i_printed = fabs(out.incl_deg - r->incl_deg);
        assert_true(d_printed <= HIGHPREC_PRINTED_ANGLE_TOL_DEG);
        assert_true(i_printed <= HIGHPREC_PRINTED_ANGLE_TOL_DEG);
        /* Full-precision angles from the file's own components. */
        const double d_ref = atan2(r->y_nt, r->x_nt) * RAD_TO_DEG;
        const double i_ref = atan2(r->z_nt, r->h_nt) * RAD_TO_DEG;
        const double d_err = angle_diff_deg(out.decl_deg, d_ref);
        const double i_err = fabs(out.incl_deg - i_ref);
        if (!(d_err <= HIGHPREC_ANGLE_TOL_DEG && i_err <= HIGHPREC_ANGLE_TOL_DEG)) {
            fail_msg("row %d: D err %.5f I err %.5f deg", i + 1, d_err, i_err);
        }

        /* Secular variation: one year later (or earlier near the end of the window). */
        const double dt = (r->decimal_year + 1.0 < 2030.0) ? 1.0 : -1.0;
        struct wmm_result other;
        assert_int_equal(evaluate_row(r, r->decimal_year + dt, &other), WMM_OK);
        assert_near((other.x_nt - out.x_nt) / dt, r->xdot_nt_per_yr, SV_TOL_NT_PER_YR, "Xdot", i + 1);
        assert_near((other.y_nt - out.y_nt) / dt, r->ydot_nt_per_yr, SV_TOL_NT_PER_YR, "Ydot", i + 1);
        assert_near((other.z_nt - out.z_nt) / dt, r->zdot_nt_per_yr, SV_TOL_NT_PER_YR, "Zdot", i + 1);

        const double d_nt[] = {out.x_nt - r->x_nt, out.y_nt - r->y_nt, out.z_nt - r->z_nt,
                               out.h_nt - r->h_nt, out.f_nt - r->f_nt};
        for (size_t k = 0; k < sizeof d_nt / sizeof d_nt[0]; k++) {
            max_nt = fmax(max_nt, fabs(d_nt[k]));
        }
        max_printed_deg = fmax(max_printed_deg, fmax(d_printed, i_printed));
        max_deg = fmax(max_deg, fmax(d_err, i_err));
        max_sv = fmax(max_sv, fabs((other.x_nt - out.x_nt) / dt - r->xdot_nt_per_yr));
        max_sv = fmax(max_sv, fabs((other.y_nt - out.y_nt) / dt - r->ydot_nt_per_yr));
        max_sv = fmax(max_sv, fabs((other.z_nt - out.z_nt) / dt - r->zdot_nt_per_yr));
    }
    print_message("100-point file: max |dXYZHF| = %.4f nT, max |dD|,|dI| = %.5f deg (vs "
                  "components), %.4f deg (vs printed), max SV err %.4f nT/yr\n",
                  max_nt, max_deg, max_printed_deg, max_sv);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_official_12_rows),
        cmocka_unit_test(test_secular_variation_2027_5),
        cmocka_unit_test(test_highprec_100_points),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
