/* Five-coefficient deviation curve: least squares on sin/cos harmonics of the heading. */
#include "calib/cal_deviation.h"
#include "calib/attitude.h"
#include "calib/linalg.h"
#include "calib/angles.h"

#include <math.h>
#include <string.h>
#include "calib/trig.h"

/* Information per point below which a harmonic is not determined (uniform headings give
 * 0.5 for every sin/cos term, 1 for the constant). */
#define MIN_INFO_PER_POINT 0.05f

static void basis(float h_deg, float f[5])
{
    float h = h_deg * RAD_PER_DEG;
    f[0] = 1.0f;
    f[1] = trig_sinf(h);
    f[2] = trig_cosf(h);
    f[3] = trig_sinf(2.0f * h);
    f[4] = trig_cosf(2.0f * h);
}

float cal_deviation_at(const struct deviation_params *p, float heading_deg)
{
    if (!p->valid) {
        return 0.0f;
    }
    float f[5];
    basis(heading_deg, f);
    return p->a + p->b * f[1] + p->c * f[2] + p->d * f[3] + p->e * f[4];
}

float cal_deviation_apply(const struct deviation_params *p, float measured_deg)
{
    return angle_wrap_360(measured_deg - cal_deviation_at(p, measured_deg));
}

enum cal_reason cal_deviation_fit(const float *measured_deg, const float *reference_deg, int n,
                                  struct deviation_params *out, float *rms_deg)
{
    memset(out, 0, sizeof(*out));
    if (n < 4) {
        return CAL_FAIL_TOO_FEW_POINTS;
    }
    /* Terms used: all five, or A B C E (index map) with four points. */
    static const int all_terms[5] = {0, 1, 2, 3, 4};
    static const int four_terms[4] = {0, 1, 2, 4};
    const int *terms = (n >= 5) ? all_terms : four_terms;
    const int k = (n >= 5) ? 5 : 4;
    float ata[25] = {0}, atb[5] = {0};
    for (int i = 0; i < n; i++) {
        if (!isfinite(measured_deg[i]) || !isfinite(reference_deg[i])) {
            return CAL_FAIL_INVALID_INPUT;
        }
        float f[5];
        basis(measured_deg[i], f);
        float dev = angle_wrap_180(measured_deg[i] - reference_deg[i]);
        for (int a = 0; a < k; a++) {
            atb[a] += f[terms[a]] * dev;
            for (int b = 0; b < k; b++) {
                ata[a * k + b] += f[terms[a]] * f[terms[b]];
            }
        }
    }
    float m[25], vec[25], eig[5];
    for (int i = 0; i < k * k; i++) {
        m[i] = ata[i] / (float)n;
    }
    if (linalg_sym_eigen(m, vec, eig, k) != 0) {
        return CAL_FAIL_NUMERICAL;
    }
    if (!(eig[0] >= MIN_INFO_PER_POINT)) {
        return CAL_FAIL_POOR_COVERAGE;
    }
    if (linalg_cholesky_solve(ata, atb, k) != 0) {
        return CAL_FAIL_NUMERICAL;
    }
    float coef[5] = {0};
    for (int a = 0; a < k; a++) {
        coef[terms[a]] = atb[a];
    }
    out->a = coef[0];
    out->b = coef[1];
    out->c = coef[2];
    out->d = coef[3];
    out->e = coef[4];
    out->valid = 1;
    if (rms_deg) {
        float ss = 0.0f;
        for (int i = 0; i < n; i++) {
            float r = angle_wrap_180(measured_deg[i] - reference_deg[i]) - cal_deviation_at(out, measured_deg[i]);
            ss += r * r;
        }
        *rms_deg = sqrtf(ss / (float)n);
    }
    return CAL_OK;
}
