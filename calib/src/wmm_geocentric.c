/*
 * wmm_geocentric.c - angles in degrees and the WGS84 geodetic -> geocentric conversion
 * for the World Magnetic Model.
 */
#include <math.h>

#include "wmm_internal.h"
#include "calib/angles.h"
#include "calib/trig.h"

/* WGS84 ellipsoid: semi-major axis and first eccentricity squared e^2 = f (2 - f),
 * f = 1 / 298.257223563. */
#define WGS84_A_KM 6378.137f
#define WGS84_E2 6.69437999014e-3f

void wmm_sincos_deg(float angle_deg, float *sin_out, float *cos_out)
{
    /* Each subtraction below is exact (Sterbenz: the operands are within a factor 2), so the
     * only rounding is in the conversion of a reduced angle of at most 45 deg to radians. */
    float s, c;
    if (angle_deg > 135.0f) {
        float r = (angle_deg - 180.0f) * RAD_PER_DEG;
        s = -trig_sinf(r);
        c = -trig_cosf(r);
    } else if (angle_deg > 45.0f) {
        float r = (angle_deg - 90.0f) * RAD_PER_DEG;
        s = trig_cosf(r);
        c = -trig_sinf(r);
    } else if (angle_deg >= -45.0f) {
        float r = angle_deg * RAD_PER_DEG;
        s = trig_sinf(r);
        c = trig_cosf(r);
    } else if (angle_deg >= -135.0f) {
        float r = (angle_deg + 90.0f) * RAD_PER_DEG;
        s = -trig_cosf(r);
        c = trig_sinf(r);
    } else {
        float r = (angle_deg + 180.0f) * RAD_PER_DEG;
        s = -trig_sinf(r);
        c = -trig_cosf(r);
    }
    /* +0 instead of -0 (cos 90 = -sin 0 above): a pole gives cos_psi = +0, and no -0 can
     * reach the atan2f() calls, whose result depends on the sign of a zero. */
    *sin_out = s + 0.0f;
    *cos_out = c + 0.0f;
}

void wmm_geodetic_to_geocentric(float sin_lat, float cos_lat, float alt_km,
                                struct wmm_geocentric *out)
{
    /* Prime-vertical radius of curvature N; the point is at distance p from the axis and
     * height z above the equatorial plane. */
    const float n_km = WGS84_A_KM / sqrtf(1.0f - WGS84_E2 * sin_lat * sin_lat);
    const float p_km = (n_km + alt_km) * cos_lat;
    const float z_km = (n_km * (1.0f - WGS84_E2) + alt_km) * sin_lat;
    const float r_km = sqrtf(p_km * p_km + z_km * z_km);
    const float inv_r = 1.0f / r_km;

    out->radius_km = r_km;
    out->sin_psi = z_km * inv_r;
    out->cos_psi = p_km * inv_r;
    /* sin(psi - lat) = (z cos lat - p sin lat) / r simplifies to -e^2 N sin lat cos lat / r,
     * and cos(psi - lat) to (N + h - e^2 N sin^2 lat) / r: the difference of two nearly equal
     * products (|psi - lat| < 0.2 deg) never has to be formed in float. */
    out->sin_dpsi = -WGS84_E2 * n_km * sin_lat * cos_lat * inv_r;
    out->cos_dpsi = (n_km + alt_km - WGS84_E2 * n_km * sin_lat * sin_lat) * inv_r;
}
