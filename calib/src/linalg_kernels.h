/*
 * linalg_kernels.h — the two inner loops every fit spends its time in (linalg_qr.c): a
 * Givens rotation applied along a row pair, and a dot product summed in order.
 *
 * On a Cortex-M4 with its single-precision FPU, two elements per pass with load/store
 * multiple: 7 instructions per element instead of the compiler's 11 (-Os) for the
 * rotation, 3 instead of 6 per term for the dot product. Each element gets the same
 * operations in the same order as the portable C below: VMLA/VNMLS round the product
 * before adding, as C does when it does not contract (-ffp-contract=off, CMakeLists.txt).
 * So both give the same bits: tests/calib_fit/kernel_check.c compares them with the plain
 * loops on the host and, under QEMU, on the Cortex-M4 (qemu_linalg_kernels_bit_exact).
 */
#ifndef CALIB_LINALG_KERNELS_H
#define CALIB_LINALG_KERNELS_H

#if defined(__ARM_ARCH_7EM__) && defined(__ARM_FP) && (__ARM_FP & 4) && defined(__thumb2__)
#define LINALG_KERNELS_M4 1
#else
#define LINALG_KERNELS_M4 0
#endif

/* (r[j], x[j]) ← (c·r[j] + s·x[j], c·x[j] − s·r[j]) for j < n; r and x do not overlap. */
static inline void linalg_givens_apply(float *r, float *x, int n, float c, float s)
{
    if (n & 1) {
        const float r0 = *r, x0 = *x;
        *r++ = c * r0 + s * x0;
        *x++ = c * x0 - s * r0;
    }
    int pairs = n >> 1;
#if LINALG_KERNELS_M4
    if (pairs > 0) {
        __asm__ volatile("1:\n\t"
                         "vldmia %[r], {s8-s9}\n\t"
                         "vldmia %[x], {s10-s11}\n\t"
                         "vmul.f32 s12, s10, %[s]\n\t"   /* s·x0 + c·r0 */
                         "vmla.f32 s12, s8, %[c]\n\t"
                         "vmul.f32 s13, s11, %[s]\n\t"   /* s·x1 + c·r1 */
                         "vmla.f32 s13, s9, %[c]\n\t"
                         "vmul.f32 s14, s8, %[s]\n\t"    /* c·x0 − s·r0 */
                         "vnmls.f32 s14, s10, %[c]\n\t"
                         "vmul.f32 s15, s9, %[s]\n\t"    /* c·x1 − s·r1 */
                         "vnmls.f32 s15, s11, %[c]\n\t"
                         "vstmia %[r]!, {s12-s13}\n\t"
                         "vstmia %[x]!, {s14-s15}\n\t"
                         "subs %[n], %[n], #1\n\t"
                         "bne 1b\n\t"
                         : [r] "+r"(r), [x] "+r"(x), [n] "+r"(pairs)
                         : [c] "t"(c), [s] "t"(s)
                         : "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "cc", "memory");
    }
#else
    for (; pairs > 0; pairs--) {
        const float r0 = r[0], r1 = r[1], x0 = x[0], x1 = x[1];
        r[0] = c * r0 + s * x0;
        r[1] = c * r1 + s * x1;
        x[0] = c * x0 - s * r0;
        x[1] = c * x1 - s * r1;
        r += 2;
        x += 2;
    }
#endif
}

/* Σ a[j]·b[j] for j < n, accumulated from 0 in the order j = 0, 1, ... */
static inline float linalg_dot_in_order(const float *a, const float *b, int n)
{
    float acc = 0.0f;
    if (n & 1) {
        acc += *a++ * *b++;
    }
    int pairs = n >> 1;
#if LINALG_KERNELS_M4
    if (pairs > 0) {
        __asm__ volatile("1:\n\t"
                         "vldmia %[a]!, {s12-s13}\n\t"
                         "vldmia %[b]!, {s14-s15}\n\t"
                         "vmla.f32 %[acc], s12, s14\n\t"
                         "vmla.f32 %[acc], s13, s15\n\t"
                         "subs %[n], %[n], #1\n\t"
                         "bne 1b\n\t"
                         : [a] "+r"(a), [b] "+r"(b), [n] "+r"(pairs), [acc] "+t"(acc)
                         :
                         : "s12", "s13", "s14", "s15", "cc", "memory");
    }
#else
    for (; pairs > 0; pairs--) {
        acc += a[0] * b[0];
        acc += a[1] * b[1];
        a += 2;
        b += 2;
    }
#endif
    return acc;
}

#endif
