/*
 * ref_math.h — double-precision reference geometry for the spine tests, written from the
 * ICD §1 conventions and independent of calib/: ZYX Euler rotations (heading ψ about Z down,
 * pitch θ about Y right, roll φ about X forward) and synthetic sensor vectors.
 *
 *   R(ψ,θ,φ) = Rz(ψ)·Ry(θ)·Rx(φ) maps body vectors to NED.
 *   Earth field in NED: F·(cos I, 0, sin I) (magnetic north, dip I positive down).
 *   Body field = Rᵀ·field; gravity-positive accelerometer = Rᵀ·(0, 0, 1).
 */
#ifndef SPINE_REF_MATH_H
#define SPINE_REF_MATH_H

#include <math.h>

#define REF_PI 3.14159265358979323846
#define REF_D2R (REF_PI / 180.0)

typedef struct {
    double v[3];
} rvec;
typedef struct {
    double m[3][3];
} rmat;

static inline rvec rvec3(double x, double y, double z)
{
    rvec r = {{x, y, z}};
    return r;
}

static inline rmat rmat_mul(rmat a, rmat b)
{
    rmat r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
        }
    }
    return r;
}

static inline rvec rmat_tmul(rmat a, rvec x)
{
    rvec r;
    for (int i = 0; i < 3; i++) {
        r.v[i] = a.m[0][i] * x.v[0] + a.m[1][i] * x.v[1] + a.m[2][i] * x.v[2];
    }
    return r;
}

static inline rvec rmat_mulv(rmat a, rvec x)
{
    rvec r;
    for (int i = 0; i < 3; i++) {
        r.v[i] = a.m[i][0] * x.v[0] + a.m[i][1] * x.v[1] + a.m[i][2] * x.v[2];
    }
    return r;
}

static inline rmat ref_rot_zyx(double heading_deg, double pitch_deg, double roll_deg)
{
    double cp = cos(heading_deg * REF_D2R), sp = sin(heading_deg * REF_D2R);
    double ct = cos(pitch_deg * REF_D2R), st = sin(pitch_deg * REF_D2R);
    double cf = cos(roll_deg * REF_D2R), sf = sin(roll_deg * REF_D2R);
    rmat rz = {{{cp, -sp, 0}, {sp, cp, 0}, {0, 0, 1}}};
    rmat ry = {{{ct, 0, st}, {0, 1, 0}, {-st, 0, ct}}};
    rmat rx = {{{1, 0, 0}, {0, cf, -sf}, {0, sf, cf}}};
    return rmat_mul(rz, rmat_mul(ry, rx));
}

/* Body-frame magnetometer (µT) and gravity-positive accelerometer (g) of an attitude. */
static inline void ref_body_vectors(double heading_deg, double pitch_deg, double roll_deg,
                                    double field_ut, double dip_deg, rvec *mag, rvec *acc)
{
    rmat r = ref_rot_zyx(heading_deg, pitch_deg, roll_deg);
    rvec f = rvec3(field_ut * cos(dip_deg * REF_D2R), 0.0, field_ut * sin(dip_deg * REF_D2R));
    *mag = rmat_tmul(r, f);
    *acc = rmat_tmul(r, rvec3(0, 0, 1));
}

/* |a − b| on the circle, degrees, in [0, 180]. */
static inline double ref_angle_diff(double a, double b)
{
    double d = fmod(a - b, 360.0);
    if (d < 0) {
        d += 360.0;
    }
    return d > 180.0 ? 360.0 - d : d;
}

#endif
