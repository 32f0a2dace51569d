/* The kernels against the loops of linalg_qr.c before them (kernel_check.h). */
#include "kernel_check.h"
#include "linalg_kernels.h"

#include <stdint.h>
#include <string.h>

#define MAX_LEN 24
#define TRIALS_PER_LEN 400

static uint32_t next_u32(uint32_t *state)
{
    uint32_t x = *state;   /* xorshift32: fixed inputs, the same on both builds */
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *state = x;
    return x;
}

/* Finite floats, one in four a special case. */
static float next_value(uint32_t *state)
{
    const uint32_t kind = next_u32(state) % 16u, u = next_u32(state);
    uint32_t bits;
    if (kind == 0u) {
        bits = u & 0x80000000u;   /* ±0 */
    } else if (kind == 1u) {
        bits = u & 0x807FFFFFu;   /* subnormal */
    } else if (kind == 2u) {
        bits = (u & 0x807FFFFFu) | 0x7E800000u;   /* ~1e38: products overflow */
    } else if (kind == 3u) {
        bits = (u & 0x80000000u) | 0x3F800000u;   /* ±1 */
    } else {
        bits = (u & 0x807FFFFFu) | ((100u + (u >> 23) % 56u) << 23);   /* 2^-27 .. 2^28 */
    }
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

/* The loops linalg_qr_add_row and linalg_tri_mul had (noinline: compiled as they were). */
__attribute__((noinline)) static void plain_rotate(float *r, float *x, int n, float c, float s)
{
    for (int j = 0; j < n; j++) {
        const float rj = r[j], xj = x[j];
        r[j] = c * rj + s * xj;
        x[j] = c * xj - s * rj;
    }
}

__attribute__((noinline)) static float plain_dot(const float *a, const float *b, int n)
{
    float acc = 0.0f;
    for (int j = 0; j < n; j++) {
        acc += a[j] * b[j];
    }
    return acc;
}

static int same_bits(const float *a, const float *b, int n)
{
    for (int i = 0; i < n; i++) {
        const int nan_a = a[i] != a[i], nan_b = b[i] != b[i];
        if (nan_a || nan_b) {
            if (!(nan_a && nan_b)) {
                return 0;
            }
            continue;   /* a NaN's payload and sign are not part of the contract */
        }
        if (memcmp(&a[i], &b[i], sizeof a[i]) != 0) {
            return 0;
        }
    }
    return 1;
}

static void count(struct kernel_check_counts *out, int same, int len)
{
    out->cases++;
    if (!same) {
        if (out->differ == 0) {
            out->first_bad_len = len;
        }
        out->differ++;
    }
}

void kernel_check_run(struct kernel_check_counts *out)
{
    uint32_t state = 0x2545F491u;
    out->cases = out->differ = 0;
    out->first_bad_len = -1;
    float r[MAX_LEN], x[MAX_LEN], r_ref[MAX_LEN], x_ref[MAX_LEN];
    for (int len = 0; len <= MAX_LEN; len++) {
        for (int trial = 0; trial < TRIALS_PER_LEN; trial++) {
            for (int i = 0; i < len; i++) {
                r[i] = r_ref[i] = next_value(&state);
                x[i] = x_ref[i] = next_value(&state);
            }
            /* c and s as a rotation's (c² + s² ≈ 1), or any two values. */
            float c = next_value(&state), s = next_value(&state);
            if (trial % 2 == 0) {
                const float a = (float)(next_u32(&state) % 2048u) / 2048.0f;
                c = 1.0f - a * a;
                s = (trial % 4 == 0) ? a : -a;
            }
            linalg_givens_apply(r, x, len, c, s);
            plain_rotate(r_ref, x_ref, len, c, s);
            count(out, same_bits(r, r_ref, len) && same_bits(x, x_ref, len), len);
            const float dot = linalg_dot_in_order(r, x, len), dot_ref = plain_dot(r, x, len);
            count(out, same_bits(&dot, &dot_ref, 1), len);
        }
    }
}
