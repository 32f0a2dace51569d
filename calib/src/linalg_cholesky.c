/* Cholesky solve for the small damped normal equations of the Gauss-Newton refinements. */
#include "calib/linalg.h"

#include <math.h>

int linalg_cholesky_solve(float *a, float *b, int n)
{
    for (int j = 0; j < n; j++) {
        float d = a[j * n + j];
        for (int k = 0; k < j; k++) {
            d -= a[j * n + k] * a[j * n + k];
        }
        if (!(d > 0.0f) || !isfinite(d)) {
            return -1;
        }
        float ljj = sqrtf(d);
        a[j * n + j] = ljj;
        for (int i = j + 1; i < n; i++) {
            float s = a[i * n + j];
            for (int k = 0; k < j; k++) {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / ljj;
        }
    }
    for (int i = 0; i < n; i++) {   /* L y = b */
        float s = b[i];
        for (int k = 0; k < i; k++) {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) {   /* L^T x = y */
        float s = b[i];
        for (int k = i + 1; k < n; k++) {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    return 0;
}
