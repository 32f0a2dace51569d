/*
 * kernel_check_main.c — tests/calib_fit/kernel_check.c on the Cortex-M4 under QEMU: the
 * assembly of calib/src/linalg_kernels.h against the plain loops it replaced, compiled here
 * by the same compiler with the same flags. Prints the counts; exit status 0 when every
 * case gives the same bits (qemu_linalg_kernels_bit_exact).
 */
#include "kernel_check.h"
#include "semihost.h"

#include <stddef.h>

/* Decimal of a non-negative count into buf (at least 21 bytes); returns buf. */
static char *decimal(long v, char *buf)
{
    char tmp[21];
    size_t n = 0;
    unsigned long u = (v < 0) ? 0ul : (unsigned long)v;
    do {
        tmp[n++] = (char)('0' + (int)(u % 10ul));
        u /= 10ul;
    } while (u != 0ul && n < sizeof tmp);
    for (size_t i = 0; i < n; i++) {
        buf[i] = tmp[n - 1 - i];
    }
    buf[n] = '\0';
    return buf;
}

int main(void)
{
    struct kernel_check_counts n;
    kernel_check_run(&n);
    char a[21], b[21];
    semihost_write0("linalg kernels on the Cortex-M4: ");
    semihost_write0(decimal(n.cases, a));
    semihost_write0(" cases, ");
    semihost_write0(decimal(n.differ, b));
    semihost_write0(" differ from the plain loops\n");
    return (n.differ == 0 && n.cases > 0) ? 0 : 1;
}
