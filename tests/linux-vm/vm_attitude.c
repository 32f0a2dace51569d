#include "vm_attitude.h"

#include <math.h>

const double vm_earth_ned_ut[3] = {20.0, 0.0, 45.0};

/* The carrier's iron, fixed in the body frame: soft iron A (symmetric, near identity) and
 * hard iron h (uT). Large enough that the uncalibrated heading is several degrees off. */
static const double k_soft[3][3] = {{1.04, 0.03, 0.00}, {0.03, 0.97, 0.02}, {0.00, 0.02, 1.01}};
static const double k_hard_ut[3] = {6.0, -4.0, 3.0};

void vm_attitude_body(const struct vm_attitude *a, int with_iron, double mag_ut[3], double acc_g[3])
{
    const double d2r = M_PI / 180.0;
    double cy = cos(a->heading_deg * d2r), sy = sin(a->heading_deg * d2r);
    double cp = cos(a->pitch_deg * d2r), sp = sin(a->pitch_deg * d2r);
    double cr = cos(a->roll_deg * d2r), sr = sin(a->roll_deg * d2r);
    /* body <- NED is (Rz(yaw) Ry(pitch) Rx(roll))^T */
    const double m[3][3] = {
        {cp * cy, cp * sy, -sp},
        {sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp},
        {cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp},
    };
    double e[3];
    for (int i = 0; i < 3; i++) {
        e[i] = m[i][0] * vm_earth_ned_ut[0] + m[i][1] * vm_earth_ned_ut[1] + m[i][2] * vm_earth_ned_ut[2];
        acc_g[i] = m[i][2]; /* gravity (0, 0, 1 g) in NED, gravity-positive */
    }
    for (int i = 0; i < 3; i++) {
        mag_ut[i] = with_iron ? k_soft[i][0] * e[0] + k_soft[i][1] * e[1] + k_soft[i][2] * e[2] + k_hard_ut[i] : e[i];
    }
}

double vm_heading_diff_deg(double a, double b)
{
    double d = fmod(a - b, 360.0);
    if (d > 180.0) {
        d -= 360.0;
    } else if (d <= -180.0) {
        d += 360.0;
    }
    return d;
}
