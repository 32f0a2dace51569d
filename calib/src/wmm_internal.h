/*
 * wmm_internal.h - private to calib/: the steps of wmm_evaluate(), split so each file has
 * one job (wmm_geocentric.c: position; wmm_synthesis.c: the spherical harmonic sum).
 */
#ifndef CALIB_WMM_INTERNAL_H
#define CALIB_WMM_INTERNAL_H

/* Where the field is evaluated, in geocentric spherical coordinates, plus the small angle
 * psi - lat (geocentric minus geodetic latitude) that rotates the result back. */
struct wmm_geocentric {
    float sin_psi, cos_psi;   /* geocentric latitude psi; cos_psi >= 0, exactly 0 at a pole */
    float radius_km;          /* distance from the Earth's centre */
    float sin_dpsi, cos_dpsi; /* psi - geodetic latitude */
};

/* sin and cos of an angle in degrees, |angle_deg| <= 180. The reduction to [-45, 45] deg is
 * done in degrees, where it is exact in float, so 90 deg gives cos = 0 and +-180 give
 * identical results; only the reduced angle is converted to radians. O(1). */
void wmm_sincos_deg(float angle_deg, float *sin_out, float *cos_out);

/* WGS84 geodetic (sin, cos of latitude, cos >= 0; height above the ellipsoid in km) to
 * geocentric. No cancellation: psi - lat comes from a closed form, not a difference. O(1). */
void wmm_geodetic_to_geocentric(float sin_lat, float cos_lat, float alt_km,
                                struct wmm_geocentric *out);

/* Degree-12 WMM2025 synthesis at pos, longitude given by its sin/cos, dt_yr years after the
 * epoch. Writes the field in the geocentric frame: field_nt[0] north (X'), [1] east (Y'),
 * [2] down (Z'). No division by cos_psi, so the poles need no special case. O(12^2) time,
 * O(12) stack. */
void wmm_synthesize(const struct wmm_geocentric *pos, float sin_lon, float cos_lon, float dt_yr,
                    float field_nt[3]);

#endif /* CALIB_WMM_INTERNAL_H */
