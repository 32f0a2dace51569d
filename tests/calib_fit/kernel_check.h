/*
 * kernel_check.h — calib/src/linalg_kernels.h against the plain loops it replaced, bit
 * for bit, on rows of every length a fit folds (0-24) and on values with signed zeros,
 * subnormals, ±1 and magnitudes up to overflow. Run on the host (the C fallback,
 * test_linalg_kernels) and on the Cortex-M4 under QEMU (the assembly,
 * targets/mps2-an386/kernel_check_main.c). No I/O.
 */
#ifndef TESTS_KERNEL_CHECK_H
#define TESTS_KERNEL_CHECK_H

struct kernel_check_counts {
    long cases;          /* rotations and dot products compared */
    long differ;         /* of them, any output bit different (NaNs as one value) */
    long first_bad_len;  /* the length of the first that differed, -1 if none */
};

void kernel_check_run(struct kernel_check_counts *out);

#endif
