/* Algebraic ellipsoid solve: smallest right singular vector of R, then centre, normalised
 * quadratic form and its symmetric square root. */
#include "calib/ellipsoid_fit.h"
#include "calib/linalg.h"

#include <math.h>

int ellipsoid_sym_sqrt(const mat3f_t *e, mat3f_t *root, float *eig_min, float *eig_max)
{
    float a[9], vec[9], eig[3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            /* Symmetrise: the callers' forms are symmetric up to rounding. */
            a[i * 3 + j] = 0.5f * (e->m[i][j] + e->m[j][i]);
        }
    }
    if (linalg_sym_eigen(a, vec, eig, 3) != 0 || !(eig[0] > 0.0f)) {
        return -1;
    }
    float sq[3] = {sqrtf(eig[0]), sqrtf(eig[1]), sqrtf(eig[2])};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            root->m[i][j] = vec[i * 3 + 0] * sq[0] * vec[j * 3 + 0] +
                            vec[i * 3 + 1] * sq[1] * vec[j * 3 + 1] +
                            vec[i * 3 + 2] * sq[2] * vec[j * 3 + 2];
        }
    }
    *eig_min = sq[0];
    *eig_max = sq[2];
    return 0;
}

int ellipsoid_w_eig_range(const mat3f_t *w, float *eig_min, float *eig_max)
{
    float a9[9], vec[9], eig[3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a9[i * 3 + j] = w->m[i][j];
        }
    }
    if (linalg_sym_eigen(a9, vec, eig, 3) != 0 || !(eig[0] > 0.0f)) {
        return -1;
    }
    *eig_min = eig[0];
    *eig_max = eig[2];
    return 0;
}

enum cal_reason ellipsoid_fit_solve(const struct ellipsoid_acc *acc, float expected_field_ut,
                                    struct ellipsoid_solution *out)
{
    enum { N = ELLIPSOID_TERMS };
    if (acc->count < N) {
        return CAL_FAIL_TOO_FEW_POINTS;
    }
    if (ellipsoid_acc_spread_ratio(acc) < ELLIPSOID_MIN_SPREAD_RATIO) {
        return CAL_FAIL_COPLANAR;
    }
    float p[N], sigma_ratio;
    if (linalg_tri_null_vector(acc->r, N, p, &sigma_ratio) != 0) {
        return CAL_FAIL_NUMERICAL;
    }
    if (!(sigma_ratio < ELLIPSOID_MAX_SIGMA_RATIO)) {
        return CAL_FAIL_POOR_COVERAGE;
    }

    mat3f_t q = {{{p[0], p[3], p[4]}, {p[3], p[1], p[5]}, {p[4], p[5], p[2]}}};
    vec3f_t lin = vec3f(p[6], p[7], p[8]);
    mat3f_t qinv;
    if (!mat3f_inverse(&q, &qinv, 1e-6f)) {
        return CAL_FAIL_NOT_ELLIPSOID;   /* cylinder/paraboloid-like: no centre */
    }
    vec3f_t uc = vec3f_scale(mat3f_mul_vec(&qinv, lin), -1.0f);
    /* (u − uc)^T Q (u − uc) = g with g = q^T Q^-1 q − q0. */
    float g = -vec3f_dot(lin, uc) - p[9];
    if (!isfinite(g) || g == 0.0f) {
        return CAL_FAIL_NOT_ELLIPSOID;
    }
    /* Sign normalisation: the form over its level value must be positive definite. */
    float inv_g = 1.0f / g;
    mat3f_t e;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            e.m[i][j] = q.m[i][j] * inv_g;
        }
    }
    mat3f_t root;
    float rmin, rmax;
    if (ellipsoid_sym_sqrt(&e, &root, &rmin, &rmax) != 0) {
        return CAL_FAIL_NOT_ELLIPSOID;
    }
    /* root maps (m − h)/s onto the unit sphere; det(root)^(-1/3) is the geometric-mean
     * radius in units of s. */
    float det_root = mat3f_det(&root);
    if (!(det_root > 0.0f) || !isfinite(det_root)) {
        return CAL_FAIL_NUMERICAL;
    }
    float natural = acc->scale_ut * cbrtf(1.0f / det_root);
    float field = (expected_field_ut > 0.0f && isfinite(expected_field_ut)) ? expected_field_ut
                                                                              : natural;
    float k = field / acc->scale_ut;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out->w.m[i][j] = root.m[i][j] * k;
        }
    }
    out->hard_iron_ut = vec3f_add(acc->centre_ut, vec3f_scale(uc, acc->scale_ut));
    out->field_ut = field;
    out->natural_field_ut = natural;
    out->axis_ratio = rmax / rmin;
    out->sigma_ratio = sigma_ratio;
    if (!vec3f_is_finite(out->hard_iron_ut) || !isfinite(natural)) {
        return CAL_FAIL_NUMERICAL;
    }
    if (!(out->axis_ratio <= ELLIPSOID_MAX_AXIS_RATIO)) {
        return CAL_FAIL_SOFT_IRON_IMPLAUSIBLE;
    }
    return CAL_OK;
}
