/*
 * wmm.h - World Magnetic Model 2025 (WMM2025, NOAA NCEI / BGS) evaluated on the device.
 *
 * Gives the main geomagnetic field (declination, inclination, intensities) at a WGS84
 * position and date. The firmware uses the declination D to turn a magnetic heading into a
 * true heading: true = magnetic + D (D east positive), see wmm_magnetic_to_true_deg().
 *
 * float32 throughout (the Cortex-M4F FPU is single precision), no heap, no state, no I/O.
 * Accuracy against NOAA's published test values, computed in float32: see docs/wmm.md
 * (better than 0.01 deg in D and I and 1 nT in X, Y, Z, H, F).
 */
#ifndef CALIB_WMM_H
#define CALIB_WMM_H

/* Validity window of the model's linear secular variation: [epoch, epoch + 5 yr). */
#define WMM_EPOCH_YEAR 2025.0f
#define WMM_VALID_UNTIL_YEAR 2030.0f

/* Inputs accepted by wmm_evaluate(); outside them it returns WMM_ERR_INPUT. */
#define WMM_ALT_MIN_M (-1000.0f)
#define WMM_ALT_MAX_M 850000.0f
/* Decimal years outside this range are refused (not merely warned about): five years
 * outside the window the model is already meaningless, and far outside the secular term
 * would overflow float. The calendar helper accepts the same years. */
#define WMM_YEAR_MIN 1900
#define WMM_YEAR_MAX 2100

/* NOAA's horizontal-intensity zones, in which a compass heading degrades (caution) or is
 * unusable (blackout). */
#define WMM_BLACKOUT_H_NT 2000.0f
#define WMM_CAUTION_H_NT 6000.0f

enum wmm_status {
    WMM_OK = 0,
    /* Result computed, but the date is outside [2025.0, 2030.0): the model's error grows
     * quickly outside its 5-year window; treat D as approximate. */
    WMM_WARN_DATE_OUTSIDE_MODEL = 1,
    /* Input rejected (non-finite, out of range, NULL, invalid date); no output written. */
    WMM_ERR_INPUT = -1,
};

enum wmm_zone {
    WMM_ZONE_NORMAL = 0,   /* H >= 6000 nT */
    WMM_ZONE_CAUTION = 1,  /* 2000 nT <= H < 6000 nT: heading reliability degraded */
    WMM_ZONE_BLACKOUT = 2, /* H < 2000 nT: compass heading unreliable; D meaningless in use */
};

struct wmm_result {
    float decl_deg;  /* D, declination, east positive, (-180, 180] */
    float incl_deg;  /* I, inclination (dip), down positive, [-90, 90] */
    float f_nt;      /* F, total intensity */
    float h_nt;      /* H, horizontal intensity */
    float x_nt;      /* X, north component (geodetic frame) */
    float y_nt;      /* Y, east component */
    float z_nt;      /* Z, down component */
    enum wmm_zone zone;
};

/*
 * wmm_date_to_decimal_year - calendar date to the WMM decimal year,
 * year + (day_of_year - 1) / days_in_year (Gregorian leap years; 1 January = year.0).
 * O(1), no memory beyond its arguments.
 * Returns WMM_OK and writes *out_year; WMM_ERR_INPUT (out_year untouched) when out_year is
 * NULL, year is outside WMM_YEAR_MIN..WMM_YEAR_MAX, month outside 1..12 or day not in the
 * month (e.g. 2025-02-29). Resolution of the float result: about 1e-4 yr (~1 h) near 2025.
 */
int wmm_date_to_decimal_year(int year, int month, int day, float *out_year);

/*
 * wmm_evaluate - the WMM2025 main field at a geodetic position and date.
 *   lat_deg       geodetic latitude, WGS84, [-90, 90] (the poles themselves are fine)
 *   lon_deg       longitude, east positive, [-180, 180] (+180 and -180 give identical results)
 *   alt_m         height above the WGS84 ellipsoid, [WMM_ALT_MIN_M, WMM_ALT_MAX_M] metres
 *   decimal_year  e.g. from wmm_date_to_decimal_year(); finite, in [WMM_YEAR_MIN, WMM_YEAR_MAX + 1)
 * Degree-12 spherical harmonic synthesis in float32, linear secular variation from 2025.0.
 * Cost: O(12^2) = 90 terms; about 9.1k instructions on Cortex-M4F (-Os; 7.2k with
 * -fno-math-errno), 9.4k on x86-64 (docs/wmm.md). Stack: 296 bytes on the deepest path
 * (Cortex-M4F, -Os, incl. sqrtf); no heap, no static state; reentrant.
 * Returns:
 *   WMM_OK                       result written, date inside [2025.0, 2030.0)
 *   WMM_WARN_DATE_OUTSIDE_MODEL  result written, date outside the validity window
 *   WMM_ERR_INPUT                out NULL, an input non-finite or out of range; *out untouched
 */
int wmm_evaluate(float lat_deg, float lon_deg, float alt_m, float decimal_year,
                 struct wmm_result *out);

/*
 * wmm_magnetic_to_true_deg - true heading from a magnetic heading and the declination:
 * magnetic_deg + decl_deg, wrapped to [0, 360). O(1). Non-finite input gives NaN.
 */
float wmm_magnetic_to_true_deg(float magnetic_deg, float decl_deg);

#endif /* CALIB_WMM_H */
