/* The Givens rotation and dot-product kernels bit for bit against the plain loops
 * (kernel_check.h). On the host this is the C fallback; the Cortex-M4 assembly runs the
 * same check under QEMU (qemu_linalg_kernels_bit_exact). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "kernel_check.h"

static void kernels_equal_the_plain_loops(void **state)
{
    (void)state;
    struct kernel_check_counts n;
    kernel_check_run(&n);
    assert_int_equal(n.cases, 2L * 25L * 400L);
    assert_int_equal(n.differ, 0);
    assert_int_equal(n.first_bad_len, -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(kernels_equal_the_plain_loops)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
