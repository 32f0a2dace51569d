/* The reduced model: hard iron and one scale only (a sphere), from the same accumulator as
 * the full ellipsoid, plus its geometric refinement. */
#include "calib/ellipsoid_fit.h"
#include "calib/linalg.h"

#include <math.h>
#include <string.h>

/* Sphere terms: u5 = (a, bx, by, bz, d) ↦ v10 = (a, a, a, 0, 0, 0, bx, by, bz, d). */
enum { N10 = ELLIPSOID_TERMS, N5 = 5 };

enum cal_reason ellipsoid_fit_solve_sphere(const struct ellipsoid_acc *acc, float expected_field_ut,
                                           struct ellipsoid_solution *out)
{
    if (acc->count < N5 + 1) {
        return CAL_FAIL_TOO_FEW_POINTS;
    }
    /* ‖R·T·u‖ is the residual of the sphere terms: reduce R·T (10×5) to its own 5×5
     * triangle row by row, then take the smallest right singular vector. */
    float r5[N5 * (N5 + 1) / 2];
    memset(r5, 0, sizeof r5);
    for (int i = 0; i < N10; i++) {
        float rij[N10];
        for (int j = 0; j < N10; j++) {
            rij[j] = (j >= i) ? acc->r[linalg_tri_index(N10, i, j)] : 0.0f;
        }
        float row[N5] = {rij[0] + rij[1] + rij[2], rij[6], rij[7], rij[8], rij[9]};
        linalg_qr_add_row(r5, N5, row);
    }
    /* As for the full fit: a second near-null direction means the data do not pin even
     * a sphere (a small arc or a plane section). */
    float u[N5], sigma_ratio;
    if (linalg_tri_null_vector(r5, N5, u, &sigma_ratio) != 0) {
        return CAL_FAIL_NUMERICAL;
    }
    if (!(sigma_ratio < ELLIPSOID_MAX_SIGMA_RATIO)) {
        return CAL_FAIL_POOR_COVERAGE;
    }
    float qa = u[0];
    vec3f_t b = vec3f(u[1], u[2], u[3]);
    float d = u[4];
    if (!(fabsf(qa) > 1e-12f)) {
        return CAL_FAIL_NOT_ELLIPSOID; /* a plane, not a sphere */
    }
    /* a|u|² + 2 b·u + d = 0: centre −b/a, radius² = |b|²/a² − d/a. */
    vec3f_t uc = vec3f_scale(b, -1.0f / qa);
    float r2 = vec3f_dot(uc, uc) - d / qa;
    if (!(r2 > 0.0f) || !isfinite(r2)) {
        return CAL_FAIL_NOT_ELLIPSOID;
    }
    float natural = acc->scale_ut * sqrtf(r2);
    float field = (expected_field_ut > 0.0f && isfinite(expected_field_ut)) ? expected_field_ut : natural;
    out->hard_iron_ut = vec3f_add(acc->centre_ut, vec3f_scale(uc, acc->scale_ut));
    out->w = mat3f_identity();
    for (int i = 0; i < 3; i++) {
        out->w.m[i][i] = field / natural;
    }
    out->field_ut = field;
    out->natural_field_ut = natural;
    out->axis_ratio = 1.0f;
    out->sigma_ratio = sigma_ratio;
    if (!vec3f_is_finite(out->hard_iron_ut) || !isfinite(natural)) {
        return CAL_FAIL_NUMERICAL;
    }
    return CAL_OK;
}

enum cal_reason ellipsoid_fit_refine_sphere(struct ellipsoid_solution *sol, const vec3f_t *m_ut, int n,
                                            int max_iter)
{
    if (n < N5) {
        return CAL_FAIL_TOO_FEW_POINTS;
    }
    vec3f_t h = sol->hard_iron_ut;
    float radius = sol->natural_field_ut;
    if (max_iter > 20) {
        max_iter = 20;
    }
    for (int it = 0; it < max_iter; it++) {
        /* Gauss-Newton on r_i = |m_i − h| − R, unknowns (h, R). */
        float jtj[16] = {0}, jtr[4] = {0};
        for (int i = 0; i < n; i++) {
            if (!vec3f_is_finite(m_ut[i])) {
                return CAL_FAIL_INVALID_INPUT;
            }
            vec3f_t d = vec3f_sub(m_ut[i], h);
            float len = vec3f_norm(d);
            if (!(len > 0.0f)) {
                continue;
            }
            float j[4] = {-d.x / len, -d.y / len, -d.z / len, -1.0f};
            float r = len - radius;
            for (int p = 0; p < 4; p++) {
                jtr[p] += j[p] * r;
                for (int q = 0; q < 4; q++) {
                    jtj[p * 4 + q] += j[p] * j[q];
                }
            }
        }
        for (int p = 0; p < 4; p++) {
            jtr[p] = -jtr[p];
        }
        if (linalg_cholesky_solve(jtj, jtr, 4) != 0) {
            return CAL_FAIL_NUMERICAL;
        }
        h = vec3f_add(h, vec3f(jtr[0], jtr[1], jtr[2]));
        radius += jtr[3];
        if (!vec3f_is_finite(h) || !(radius > 0.0f)) {
            return CAL_FAIL_NUMERICAL;
        }
        if (fabsf(jtr[0]) + fabsf(jtr[1]) + fabsf(jtr[2]) + fabsf(jtr[3]) < 1e-6f * radius) {
            break;
        }
    }
    sol->hard_iron_ut = h;
    sol->natural_field_ut = radius;
    sol->w = mat3f_identity();
    for (int i = 0; i < 3; i++) {
        sol->w.m[i][i] = sol->field_ut / radius;
    }
    return CAL_OK;
}
