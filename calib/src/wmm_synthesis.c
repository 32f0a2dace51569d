/*
 * wmm_synthesis.c - the WMM2025 spherical harmonic sum (degree and order 12) in float32.
 *
 * With Schmidt semi-normalised associated Legendre functions P_n^m(sin psi), geocentric
 * latitude psi, longitude lon and (a/r), a = 6371.2 km (WMM technical report):
 *   X' = -sum (a/r)^(n+2) (g cos m lon + h sin m lon) dP_n^m/dpsi
 *   Y' =  sum (a/r)^(n+2) m (g sin m lon - h cos m lon) P_n^m / cos psi
 *   Z' = -sum (n+1) (a/r)^(n+2) (g cos m lon + h sin m lon) P_n^m
 * P_n^m carries the factor cos^m psi, so we recur on Q_n^m = P_n^m / cos^m psi (a polynomial
 * in sin psi) and its derivative Q' = dQ/d(sin psi), and put the powers of cos psi back:
 *   P = c^m Q,  dP/dpsi = c^(m-1) (c^2 Q' - m s Q),  P / cos psi = c^(m-1) Q.
 * Nothing is divided by cos psi, so the geographic poles (c = 0) are ordinary points: this
 * is the same limit the WMM report's polar special case for Y' computes.
 * Loop order m outer, n inner: the three-term recursion in n only needs the last two values,
 * so no (n, m) table is kept. Stack: 13 floats of (a/r)^(n+2) plus scalars.
 */
#include <math.h>

#include "wmm_coeffs.h"
#include "wmm_internal.h"

/* Geomagnetic reference radius of the WMM (the mean Earth radius it is defined on). */
#define WMM_REFERENCE_RADIUS_KM 6371.2f

void wmm_synthesize(const struct wmm_geocentric *pos, float sin_lon, float cos_lon, float dt_yr,
                    float field_nt[3])
{
    const float s = pos->sin_psi;
    const float c = pos->cos_psi;

    float ratio_pow[WMM_MAX_DEGREE + 1]; /* (a/r)^(n+2), n = 0..12 */
    const float ratio = WMM_REFERENCE_RADIUS_KM / pos->radius_km;
    float power = ratio;
    for (int n = 0; n <= WMM_MAX_DEGREE; n++) {
        power *= ratio;
        ratio_pow[n] = power;
    }

    float north = 0.0f, east = 0.0f, down = 0.0f;
    float cos_mlon = 1.0f, sin_mlon = 0.0f; /* cos(m lon), sin(m lon) */
    float c_pow_m = 1.0f;                   /* c^m */
    float c_pow_m_minus_1 = 0.0f;           /* c^(m-1); unused (times m = 0) for m = 0 */
    float q_sectoral = 1.0f;                /* Q_m^m */

    for (int m = 0; m <= WMM_MAX_DEGREE; m++) {
        if (m >= 1) {
            /* Angle addition; 12 steps of rounding are far below the 1 nT budget. */
            const float next_cos = cos_mlon * cos_lon - sin_mlon * sin_lon;
            sin_mlon = sin_mlon * cos_lon + cos_mlon * sin_lon;
            cos_mlon = next_cos;
            c_pow_m_minus_1 = c_pow_m;
            c_pow_m *= c;
        }
        if (m >= 2) {
            /* Schmidt: P_m^m = sqrt((2m-1)/(2m)) cos psi P_(m-1)^(m-1); P_1^1 = cos psi. */
            q_sectoral *= sqrtf((float)(2 * m - 1) / (float)(2 * m));
        }

        float q = q_sectoral, dq = 0.0f;           /* Q_n^m and Q', starting at n = m */
        float q_prev = 0.0f, dq_prev = 0.0f;       /* Q_(n-1)^m ... after the shift, n-2 */
        float root_prev = 0.0f;                    /* sqrt((n-1)^2 - m^2) */
        for (int n = m; n <= WMM_MAX_DEGREE; n++) {
            if (n > m) {
                /* Q_n = ((2n-1) s Q_(n-1) - sqrt((n-1)^2 - m^2) Q_(n-2)) / sqrt(n^2 - m^2) */
                const float root = sqrtf((float)(n * n - m * m));
                const float inv_root = 1.0f / root;
                const float alpha = (float)(2 * n - 1) * inv_root;
                const float beta = root_prev * inv_root;
                const float q_next = alpha * s * q - beta * q_prev;
                const float dq_next = alpha * (q + s * dq) - beta * dq_prev;
                q_prev = q;
                dq_prev = dq;
                q = q_next;
                dq = dq_next;
                root_prev = root;
            }
            if (n == 0) {
                continue; /* the monopole has no coefficient */
            }
            const int k = wmm_term_index(n, m);
            const float g = wmm_g_nt[k] + dt_yr * wmm_gdot_nt_per_yr[k];
            const float h = wmm_h_nt[k] + dt_yr * wmm_hdot_nt_per_yr[k];
            const float cos_term = g * cos_mlon + h * sin_mlon;
            const float sin_term = g * sin_mlon - h * cos_mlon;
            const float rp = ratio_pow[n];

            const float p_nm = c_pow_m * q;
            const float dp_nm = (m == 0) ? c * dq
                                         : c_pow_m_minus_1 * (c * c * dq - (float)m * s * q);
            north -= rp * cos_term * dp_nm;
            east += rp * (float)m * c_pow_m_minus_1 * q * sin_term;
            down -= (float)(n + 1) * rp * cos_term * p_nm;
        }
    }
    field_nt[0] = north;
    field_nt[1] = east;
    field_nt[2] = down;
}
