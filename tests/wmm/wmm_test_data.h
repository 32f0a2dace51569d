/*
 * wmm_test_data.h - readers for NOAA's WMM2025 test-value files (copies in data/wmm/),
 * parsed at test time so the expected numbers are NOAA's, not retyped.
 */
#ifndef WMM_TEST_DATA_H
#define WMM_TEST_DATA_H

#include <stddef.h>

/* One row of either file, in the units of the files except where noted. */
struct wmm_test_row {
    double decimal_year;
    double alt_km;
    double lat_deg;
    double lon_deg; /* as in the file: WMM2025_TEST_VALUES.txt uses 0..360 */
    double x_nt, y_nt, z_nt, h_nt, f_nt;
    double incl_deg, decl_deg;
    double xdot_nt_per_yr, ydot_nt_per_yr, zdot_nt_per_yr; /* 0 if the file has none */
};

/* Maximum rows either file has, with margin. */
#define WMM_TEST_MAX_ROWS 128

/* WMM2025_TEST_VALUES.txt: fields date, height (km), lat, lon, X, Y, Z, H, F, I, D, GV,
 * Xdot, Ydot, Zdot, ... Returns the number of rows read, or -1 if the file cannot be read
 * or a row is malformed. */
int wmm_read_test_values(const char *path, struct wmm_test_row *rows, size_t max_rows);

/* WMM2025_TEST_VALUES_100pt_HIGHPREC.txt: fields year, altitude (km), lat, lon, D, I, H,
 * X, Y, Z, F, then rates. Same return convention. */
int wmm_read_highprec_values(const char *path, struct wmm_test_row *rows, size_t max_rows);

/* Longitude in (-180, 180], the range wmm_evaluate() accepts. */
double wmm_test_wrap_lon(double lon_deg);

#endif /* WMM_TEST_DATA_H */
