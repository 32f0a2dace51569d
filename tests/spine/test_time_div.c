/* time_us_to_s() against the compiler's own 64-bit division on edge and random values. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "firmware/time_div.h"

static void check(uint64_t t)
{
    assert_int_equal(time_us_to_s(t), (uint32_t)(t / 1000000u));
}

static void test_edges(void **state)
{
    (void)state;
    const uint64_t edges[] = {0u, 1u, 63u, 64u, 999999u, 1000000u, 1000001u, 15625u * 64u - 1u,
                              4294967295u, 4294967296u, 4294967295000000u, 4294967296000000u - 1u,
                              4294967296000000u, UINT64_MAX, UINT64_MAX - 1u, (uint64_t)1 << 63};
    for (size_t i = 0; i < sizeof edges / sizeof edges[0]; i++) {
        check(edges[i]);
        if (edges[i] > 0u) {
            check(edges[i] - 1u);
        }
    }
}

static void test_random(void **state)
{
    (void)state;
    uint64_t x = 0x9E3779B97F4A7C15u;
    for (int i = 0; i < 200000; i++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        check(x);
        check(x >> (i % 64));   /* every magnitude */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_edges), cmocka_unit_test(test_random)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
