/* calib/trig.h against double-precision sin/cos (glibc, correctly rounded to far below a
 * float ulp) over the whole range the firmware uses and beyond: every float in [−4, 4]
 * with a stride, a dense grid and random arguments to TRIG_EXACT_MAX_RAD, every multiple of
 * π/2 up to k = 4095 and its neighbours (where the reduction cancels most), and the large
 * and non-finite arguments. The bound: error ≤ 2 ulp of the exact value + 2^-27 (measured: 1.49 ulp). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "calib/trig.h"

static double worst_ulp, worst_abs;

static double ulp_of(double v)
{
    float f = (float)fabs(v);
    return (double)nextafterf(f, INFINITY) - (double)f;
}

static void check(float x)
{
    const double d = (double)x;
    const double s = sin(d), c = cos(d);
    const double es = fabs((double)trig_sinf(x) - s), ec = fabs((double)trig_cosf(x) - c);
    const double ls = ulp_of(s), lc = ulp_of(c);
    worst_abs = fmax(worst_abs, fmax(es, ec));
    if (fabs(s) > 1e-3) {
        worst_ulp = fmax(worst_ulp, es / ls);
    }
    if (fabs(c) > 1e-3) {
        worst_ulp = fmax(worst_ulp, ec / lc);
    }
    if (!(es <= 2.0 * ls + 0x1p-27) || !(ec <= 2.0 * lc + 0x1p-27)) {
        fail_msg("x = %.9g: sin err %.3g (ulp %.3g), cos err %.3g (ulp %.3g)", (double)x, es, ls, ec, lc);
    }
}

static void test_small_arguments(void **state)
{
    (void)state;
    /* Every 101st float bit pattern in [0, 4] (10 million) and its negative. */
    uint32_t hi;
    float four = 4.0f;
    memcpy(&hi, &four, sizeof hi);
    for (uint32_t u = 0; u <= hi; u += 101u) {
        float x;
        memcpy(&x, &u, sizeof x);
        check(x);
        check(-x);
    }
}

static void test_whole_domain(void **state)
{
    (void)state;
    const int n = 4000000;
    for (int i = 0; i <= n; i++) {
        check((float)(-TRIG_EXACT_MAX_RAD + 2.0 * TRIG_EXACT_MAX_RAD * i / n));
    }
    uint64_t r = 88172645463325252u;
    for (int i = 0; i < 2000000; i++) {
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        double u = (double)(r >> 11) / 9007199254740992.0;
        check((float)((2.0 * u - 1.0) * TRIG_EXACT_MAX_RAD));
        check((float)(ldexp(1.0, (int)(r % 40u) - 28) * (2.0 * u - 1.0)));   /* every magnitude */
    }
    for (int k = -4095; k <= 4095; k++) {   /* |k·π/2| ≤ TRIG_EXACT_MAX_RAD */
        float x = (float)(k * 1.5707963267948966);
        for (int j = 0; j < 6; j++) {
            check(x);
            x = nextafterf(x, INFINITY);
        }
    }
    print_message("trig: worst %.3f ulp (|value| > 1e-3), worst absolute %.3g over |x| <= %.0f\n", worst_ulp,
                  worst_abs, (double)TRIG_EXACT_MAX_RAD);
}

static void test_beyond_and_special(void **state)
{
    (void)state;
    /* Beyond the exact range: the reduction by whole turns keeps the error near ulp(x). */
    for (float x = TRIG_EXACT_MAX_RAD; x < 1.0e6f; x *= 1.37f) {
        const double tol = 4.0 * (double)(nextafterf(x, INFINITY) - x) + 1e-6;
        assert_true(fabs((double)trig_sinf(x) - sin((double)x)) <= tol);
        assert_true(fabs((double)trig_cosf(-x) - cos((double)x)) <= tol);
    }
    assert_true(trig_sinf(3.0e7f) == 0.0f && trig_cosf(-3.0e7f) == 1.0f);   /* documented */
    assert_true(isnan(trig_sinf(NAN)) && isnan(trig_cosf(NAN)));
    assert_true(isnan(trig_sinf(INFINITY)) && isnan(trig_cosf(-INFINITY)));
    assert_true(trig_sinf(0.0f) == 0.0f && trig_cosf(0.0f) == 1.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_small_arguments), cmocka_unit_test(test_whole_domain),
                                       cmocka_unit_test(test_beyond_and_special)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
