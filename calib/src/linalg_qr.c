/* Incremental Givens QR: the on-line accumulator behind the ellipsoid and ellipse fits. */
#include "calib/linalg.h"
#include "linalg_kernels.h"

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
        linalg_givens_apply(ri + 1, row + i + 1, n - i - 1, c, s);
    }
}

void linalg_tri_mul(const float *r_packed, int n, const float *v, float *out)
{
    const float *row = r_packed;
    for (int i = 0; i < n; i++) {
        const int len = n - i;
        out[i] = linalg_dot_in_order(row, v + i, len);
        row += len;
    }
}
