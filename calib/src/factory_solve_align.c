/* Factory alignment helpers: fixture gravity, absolute orientation (Horn), faces. */
#include <math.h>

#include "calib/factory_solve.h"
#include "calib/linalg.h"
#include "calib/trig.h"

#define DEG_TO_RAD 0.017453292519943295f

vec3f_t factory_gravity_from_angles(float pitch_deg, float roll_deg)
{
    /* Third row of (Rz·Ry·Rx)ᵀ applied to down = (0, 0, 1): gravity-positive reading. */
    float sp = trig_sinf(pitch_deg * DEG_TO_RAD), cp = trig_cosf(pitch_deg * DEG_TO_RAD);
    float sr = trig_sinf(roll_deg * DEG_TO_RAD), cr = trig_cosf(roll_deg * DEG_TO_RAD);
    return vec3f(-sp, sr * cp, cr * cp);
}

int factory_absolute_orientation(const vec3f_t *a, const vec3f_t *b, int n, mat3f_t *r)
{
    /* S = Σ a bᵀ; the unit quaternion maximising Σ b·(R a) is the top eigenvector of Horn's
     * symmetric 4×4 N(S). */
    float s[3][3] = {{0}};
    for (int i = 0; i < n; i++) {
        const float av[3] = {a[i].x, a[i].y, a[i].z}, bv[3] = {b[i].x, b[i].y, b[i].z};
        for (int p = 0; p < 3; p++) {
            for (int q = 0; q < 3; q++) {
                s[p][q] += av[p] * bv[q];
            }
        }
    }
    float nm[16] = {
        s[0][0] + s[1][1] + s[2][2], s[1][2] - s[2][1], s[2][0] - s[0][2], s[0][1] - s[1][0],
        s[1][2] - s[2][1], s[0][0] - s[1][1] - s[2][2], s[0][1] + s[1][0], s[2][0] + s[0][2],
        s[2][0] - s[0][2], s[0][1] + s[1][0], -s[0][0] + s[1][1] - s[2][2], s[1][2] + s[2][1],
        s[0][1] - s[1][0], s[2][0] + s[0][2], s[1][2] + s[2][1], -s[0][0] - s[1][1] + s[2][2],
    };
    float vec[16], eig[4];
    if (n < 2 || linalg_sym_eigen(nm, vec, eig, 4) != 0) {
        return -1;
    }
    /* Directions all along one axis leave the rotation about it free: the two largest
     * eigenvalues then coincide. */
    if (!(eig[3] - eig[2] > 1e-3f * (float)n)) {
        return -1;
    }
    float w = vec[0 * 4 + 3], x = vec[1 * 4 + 3], y = vec[2 * 4 + 3], z = vec[3 * 4 + 3];
    mat3f_t m = {{{w * w + x * x - y * y - z * z, 2.0f * (x * y - w * z), 2.0f * (x * z + w * y)},
                  {2.0f * (x * y + w * z), w * w - x * x + y * y - z * z, 2.0f * (y * z - w * x)},
                  {2.0f * (x * z - w * y), 2.0f * (y * z + w * x), w * w - x * x - y * y + z * z}}};
    *r = m;
    return 0;
}

int factory_faces_visited(const struct factory_position *pos, int n, unsigned *mask)
{
    unsigned m = 0;
    for (int i = 0; i < n; i++) {
        vec3f_t a = pos[i].acc_raw_g;
        float len = vec3f_norm(a);
        if (!(len > 0.0f)) {
            continue;
        }
        const float c[3] = {a.x / len, a.y / len, a.z / len};
        for (int k = 0; k < 3; k++) {
            if (c[k] >= FACTORY_FACE_MIN_COS) {
                m |= 1u << (2 * k);
            } else if (c[k] <= -FACTORY_FACE_MIN_COS) {
                m |= 1u << (2 * k + 1);
            }
        }
    }
    int count = 0;
    for (int k = 0; k < 6; k++) {
        count += (int)((m >> k) & 1u);
    }
    if (mask) {
        *mask = m;
    }
    return count;
}
