/* The ellipsoid fit's fixed-size accumulator: Givens-QR of the 10-term design matrix plus
 * Welford scatter statistics for the coplanarity test. */
#include "calib/ellipsoid_fit.h"
#include "calib/linalg.h"

#include <math.h>
#include <string.h>

void ellipsoid_acc_init(struct ellipsoid_acc *acc, float field_scale_ut)
{
    memset(acc, 0, sizeof(*acc));
    acc->scale_ut = ellipsoid_scale_ut(field_scale_ut);
}

enum cal_reason ellipsoid_acc_set_centre(struct ellipsoid_acc *acc, vec3f_t centre_ut)
{
    if (acc->count != 0 || !ellipsoid_sample_ok(centre_ut)) {
        return CAL_FAIL_INVALID_INPUT;
    }
    acc->centre_ut = centre_ut;
    acc->centre_set = 1;
    return CAL_OK;
}

enum cal_reason ellipsoid_acc_add(struct ellipsoid_acc *acc, vec3f_t m_ut)
{
    if (!ellipsoid_sample_ok(m_ut)) {
        return CAL_FAIL_INVALID_INPUT;
    }
    if (!acc->centre_set) {
        /* The first sample is within one field radius of the true centre: good enough to
         * keep all quadratic terms O(1), even with a hard iron larger than the field. */
        acc->centre_ut = m_ut;
        acc->centre_set = 1;
    }
    vec3f_t u = vec3f_scale(vec3f_sub(m_ut, acc->centre_ut), 1.0f / acc->scale_ut);
    float row[ELLIPSOID_TERMS] = {
        u.x * u.x, u.y * u.y, u.z * u.z,
        2.0f * u.x * u.y, 2.0f * u.x * u.z, 2.0f * u.y * u.z,
        2.0f * u.x, 2.0f * u.y, 2.0f * u.z, 1.0f,
    };
    linalg_qr_add_row(acc->r, ELLIPSOID_TERMS, row);

    acc->count++;
    float n = (float)acc->count;
    vec3f_t d = vec3f_sub(u, acc->mean_u);
    acc->mean_u = vec3f_add(acc->mean_u, vec3f_scale(d, 1.0f / n));
    float w = (n - 1.0f) / n;   /* delta·(u − new mean) = delta·delta·(n−1)/n */
    acc->scatter_u[0] += w * d.x * d.x;
    acc->scatter_u[1] += w * d.y * d.y;
    acc->scatter_u[2] += w * d.z * d.z;
    acc->scatter_u[3] += w * d.x * d.y;
    acc->scatter_u[4] += w * d.x * d.z;
    acc->scatter_u[5] += w * d.y * d.z;
    return CAL_OK;
}

float ellipsoid_acc_spread_ratio(const struct ellipsoid_acc *acc)
{
    if (acc->count < 3) {
        return 0.0f;
    }
    const float *s = acc->scatter_u;
    float a[9] = {s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2]};
    float vec[9], eig[3];
    if (linalg_sym_eigen(a, vec, eig, 3) != 0 || !(eig[2] > 0.0f)) {
        return 0.0f;
    }
    float r = eig[0] / eig[2];
    return (r > 0.0f) ? r : 0.0f;
}
