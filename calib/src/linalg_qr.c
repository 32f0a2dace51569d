/* Incremental Givens QR: the on-line accumulator behind the ellipsoid and ellipse fits. */
#include "calib/linalg.h"

#include <math.h>

void linalg_qr_add_row(float *r_packed, int n, float *row)
{
    float *ri = r_packed;   /* row i of R from its diagonal: n − i floats */
    for (int i = 0; i < n; ri += n - i, i++) {
        float x = row[i];
        if (x == 0.0f) {
            continue;
        }
        float d = ri[0];
        /* sqrtf (one instruction on the FPU) where the squares are safe, which is every
         * row the calibrations fold; hypotf, a library call, only for extreme rows. */
        const float ss = d * d + x * x;
        float rho = (ss > 1e-30f && ss < 1e30f) ? sqrtf(ss) : hypotf(d, x);
        float c = d / rho;
        float s = x / rho;
        ri[0] = rho;
        row[i] = 0.0f;
        for (int j = i + 1; j < n; j++) {
            float rij = ri[j - i];
            float xj = row[j];
            ri[j - i] = c * rij + s * xj;
            row[j] = c * xj - s * rij;
        }
    }
}

void linalg_tri_mul(const float *r_packed, int n, const float *v, float *out)
{
    const float *row = r_packed;
    for (int i = 0; i < n; i++) {
        const int len = n - i;
        const float *c = v + i;
        float s = 0.0f;
        for (int j = 0; j < len; j++) {
            s += row[j] * c[j];
        }
        out[i] = s;
        row += len;
    }
}
