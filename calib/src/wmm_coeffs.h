/*
 * wmm_coeffs.h - private to calib/: the WMM2025 coefficient tables (defined in the
 * generated wmm2025_coeffs.c) and how they are indexed.
 */
#ifndef CALIB_WMM_COEFFS_H
#define CALIB_WMM_COEFFS_H

#define WMM_MAX_DEGREE 12
/* Terms (n, m) for n = 1..12, m = 0..n: sum of (n + 1) = 12 * 15 / 2. */
#define WMM_TERM_COUNT (WMM_MAX_DEGREE * (WMM_MAX_DEGREE + 3) / 2)

/* Flat index of term (n, m), n >= 1, 0 <= m <= n: the order of the .COF file. */
static inline int wmm_term_index(int n, int m)
{
    return n * (n + 1) / 2 - 1 + m;
}

extern const float wmm_epoch_year;                         /* 2025.0 */
extern const float wmm_g_nt[WMM_TERM_COUNT];               /* g_n^m at the epoch */
extern const float wmm_h_nt[WMM_TERM_COUNT];               /* h_n^m at the epoch (0 for m = 0) */
extern const float wmm_gdot_nt_per_yr[WMM_TERM_COUNT];     /* secular variation of g */
extern const float wmm_hdot_nt_per_yr[WMM_TERM_COUNT];     /* secular variation of h */

#endif /* CALIB_WMM_COEFFS_H */
