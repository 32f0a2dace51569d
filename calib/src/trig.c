/* Bounded-range float sine and cosine (trig.h). */
#include "calib/trig.h"

#include <math.h>

/* π/2 = C1 + C2 + C3: C1 has 8 significant bits and C2 12, so k·C1 and k·C2 are exact in
 * float for |k| ≤ 4096; C3 is the rest rounded to float (left over: 1.7e-15). */
#define PIO2_C1 1.5703125f
#define PIO2_C2 4.837512969970703125e-4f
#define PIO2_C3 7.549790126404332e-8f
#define TWO_OVER_PI 0.636619772367581343f
#define TWO_PI 6.28318530717958648f
#define INV_TWO_PI 0.159154943091895336f
#define NO_FRACTION 16777216.0f /* 2^24 */

/* x = k·π/2 + r, |r| ≤ ~π/4; returns r, k mod 4 in *quadrant. */
static float reduce(float x, unsigned *quadrant)
{
    float ax = fabsf(x);
    if (!(ax < NO_FRACTION)) {
        *quadrant = 0u;
        return isfinite(x) ? 0.0f : x - x; /* huge: as 0; inf/NaN: NaN */
    }
    if (ax > TRIG_EXACT_MAX_RAD) {
        /* Whole turns first (|turns| < 2^24 / 2π: fits an int32). */
        float turns = (float)(int)(x * INV_TWO_PI);
        x = x - turns * TWO_PI;
    }
    float t = x * TWO_OVER_PI;
    int k = (int)(t + (t >= 0.0f ? 0.5f : -0.5f));
    float kf = (float)k;
    float r = ((x - kf * PIO2_C1) - kf * PIO2_C2) - kf * PIO2_C3;
    *quadrant = (unsigned)k & 3u;
    return r;
}

/* Taylor series of sin and cos about 0, |r| ≤ π/4 (Horner in r²). */
static float sin_poly(float r)
{
    float z = r * r;
    return r + r * z * (-1.0f / 6.0f + z * (1.0f / 120.0f + z * (-1.0f / 5040.0f + z * (1.0f / 362880.0f))));
}

static float cos_poly(float r)
{
    float z = r * r;
    return 1.0f + z * (-0.5f + z * (1.0f / 24.0f + z * (-1.0f / 720.0f + z * (1.0f / 40320.0f +
                                                                               z * (-1.0f / 3628800.0f)))));
}

float trig_sinf(float x)
{
    unsigned q;
    float r = reduce(x, &q);
    switch (q) {
    case 0u: return sin_poly(r);
    case 1u: return cos_poly(r);
    case 2u: return -sin_poly(r);
    default: return -cos_poly(r);
    }
}

float trig_cosf(float x)
{
    unsigned q;
    float r = reduce(x, &q);
    switch (q) {
    case 0u: return cos_poly(r);
    case 1u: return -sin_poly(r);
    case 2u: return -cos_poly(r);
    default: return sin_poly(r);
    }
}
