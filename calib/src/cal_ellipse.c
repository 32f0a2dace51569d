/* 2-D conic fit of the levelled horizontal field. */
#include "calib/cal_ellipse.h"
#include "calib/ellipsoid_fit.h"
#include "calib/linalg.h"

#include <math.h>
#include <string.h>

void ellipse_acc_init(struct ellipse_acc *acc, float field_scale_ut)
{
    memset(acc, 0, sizeof(*acc));
    acc->scale_ut = ellipsoid_scale_ut(field_scale_ut);
}

enum cal_reason ellipse_acc_add(struct ellipse_acc *acc, float x_ut, float y_ut)
{
    if (!isfinite(x_ut) || !isfinite(y_ut) || !(hypotf(x_ut, y_ut) < ELLIPSOID_MAX_SAMPLE_UT)) {
        return CAL_FAIL_INVALID_INPUT;
    }
    if (acc->count == 0) {
        acc->centre_x_ut = x_ut;   /* within one radius of the centre: terms stay O(1) */
        acc->centre_y_ut = y_ut;
    }
    float inv = 1.0f / acc->scale_ut;
    float x = (x_ut - acc->centre_x_ut) * inv, y = (y_ut - acc->centre_y_ut) * inv;
    float row[ELLIPSE_TERMS] = {x * x, 2.0f * x * y, y * y, 2.0f * x, 2.0f * y, 1.0f};
    linalg_qr_add_row(acc->r, ELLIPSE_TERMS, row);
    acc->count++;
    return CAL_OK;
}

enum cal_reason ellipse_fit_solve(const struct ellipse_acc *acc, struct ellipse_solution *out)
{
    enum { N = ELLIPSE_TERMS };
    if (acc->count < 5) {
        return CAL_FAIL_TOO_FEW_POINTS;
    }
    /* Exactly 5 samples determine the conic: sigma_min is 0 and the ratio test is moot. */
    float p[N], sigma_ratio;
    if (linalg_tri_null_vector(acc->r, N, p, &sigma_ratio) != 0) {
        return CAL_FAIL_NUMERICAL;
    }
    if (!(sigma_ratio < ELLIPSOID_MAX_SIGMA_RATIO)) {
        return CAL_FAIL_POOR_COVERAGE;
    }
    /* Q = [[p0 p1][p1 p2]], linear (p3, p4), constant p5. Centre uc = −Q⁻¹ l. */
    float det = p[0] * p[2] - p[1] * p[1];
    if (!(det != 0.0f) || !isfinite(det)) {
        return CAL_FAIL_NOT_ELLIPSOID;
    }
    float ucx = -(p[2] * p[3] - p[1] * p[4]) / det;
    float ucy = -(-p[1] * p[3] + p[0] * p[4]) / det;
    float g = -(p[3] * ucx + p[4] * ucy) - p[5];
    if (!isfinite(g) || g == 0.0f) {
        return CAL_FAIL_NOT_ELLIPSOID;
    }
    float e[4] = {p[0] / g, p[1] / g, p[1] / g, p[2] / g};
    float vec[4], eig[2];
    if (linalg_sym_eigen(e, vec, eig, 2) != 0) {
        return CAL_FAIL_NUMERICAL;
    }
    if (!(eig[0] > 0.0f)) {
        return CAL_FAIL_NOT_ELLIPSOID;
    }
    float s0 = sqrtf(eig[0]), s1 = sqrtf(eig[1]);
    /* root maps (p − h)/s onto the unit circle; 1/sqrt(det root) is the mean radius. */
    float norm = 1.0f / sqrtf(s0 * s1);   /* makes det W2 = 1 */
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2; j++) {
            out->w[i][j] = norm * (vec[i * 2 + 0] * s0 * vec[j * 2 + 0] + vec[i * 2 + 1] * s1 * vec[j * 2 + 1]);
        }
    }
    out->hard_x_ut = acc->centre_x_ut + ucx * acc->scale_ut;
    out->hard_y_ut = acc->centre_y_ut + ucy * acc->scale_ut;
    out->radius_ut = acc->scale_ut * norm;
    out->axis_ratio = s1 / s0;
    out->sigma_ratio = sigma_ratio;
    if (!isfinite(out->hard_x_ut) || !isfinite(out->hard_y_ut) || !isfinite(out->radius_ut)) {
        return CAL_FAIL_NUMERICAL;
    }
    if (!(out->axis_ratio <= ELLIPSE_MAX_AXIS_RATIO)) {
        return CAL_FAIL_SOFT_IRON_IMPLAUSIBLE;
    }
    return CAL_OK;
}
