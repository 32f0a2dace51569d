/* firmware/text.c: bounded text building and strict number parsing. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "decimal_double.h"
#include "firmware/text.h"

static int parse_f(const char *s, float *out) { return text_parse_float(s, strlen(s), out); }
static int parse_d(const char *s, double *out) { return text_parse_double(s, strlen(s), out); }
static int parse_i(const char *s, int32_t *out) { return text_parse_int(s, strlen(s), out); }

static void test_parse_float_accepts(void **state)
{
    (void)state;
    const struct {
        const char *s;
        double want;
    } ok[] = {{"1", 1.0},       {"-0.5", -0.5},   {"+3.", 3.0},      {".5", 0.5},     {"1e3", 1000.0},
              {"1E-2", 0.01},   {"0", 0.0},       {"-0", 0.0},       {"007", 7.0},    {"1e+5", 1e5},
              {"-.5e1", -5.0},  {"123.456", 123.456}, {"2.5E+01", 25.0}, {"1e-38", 1e-38}, {"3e38", 3e38},
              {"12345678901234567890", 1.2345678901234567e19}, {"0.000001", 1e-6}, {"-359.99", -359.99}};
    for (unsigned i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        float v = 12345.0f;
        int r = parse_f(ok[i].s, &v);
        if (!r || fabs(v - ok[i].want) > 1e-6 * fabs(ok[i].want)) {
            print_error("\"%s\": r=%d v=%.9g want %.9g\n", ok[i].s, r, (double)v, ok[i].want);
        }
        assert_int_equal(r, 1);
        assert_true(fabs(v - ok[i].want) <= 1e-6 * fabs(ok[i].want));
        /* Nearest float, like the compiler's own conversion of the literal. */
        assert_true(fabsf(v - (float)ok[i].want) <= fabsf((float)ok[i].want) * 1.2e-7f);
    }
}

static void test_parse_float_rejects(void **state)
{
    (void)state;
    const char *bad[] = {"",    "-",   "+",     ".",    "1e",   "1e+",    "1e-",   "nan",  "NaN",   "inf",
                         "-inf", "Infinity", "1.2.3", " 1", "1 ", "0x10", "1e999", "1e100", "e5", "+-1",
                         "1,5", "1e5.0", "--1", "1f", "4e38", "1e39", "-1e39", "1..", "..1", "\t1",
                         /* overflow while more than 10 decades are left to scale by */
                         "1e99", "-122.E62", "5e58"};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        float v = 42.0f;
        int r = parse_f(bad[i], &v);
        if (r) {
            print_error("\"%s\" accepted as %g\n", bad[i], (double)v);
        }
        assert_int_equal(r, 0);
        assert_true(v == 42.0f); /* untouched */
    }
}

static void test_parse_exact_length(void **state)
{
    (void)state;
    float v;
    assert_int_equal(text_parse_float("12abc", 2, &v), 1);
    assert_true(v == 12.0f);
    assert_int_equal(text_parse_float("12abc", 3, &v), 0);
    assert_int_equal(text_parse_float("1", 0, &v), 0);
    int32_t i;
    assert_int_equal(text_parse_int("123,4", 3, &i), 1);
    assert_int_equal(i, 123);
}

static void test_parse_double(void **state)
{
    (void)state;
    double v;
    /* Full double precision for log times and fields. */
    assert_int_equal(parse_d("123.456789012345", &v), 1);
    assert_true(v == 123.456789012345);
    assert_int_equal(parse_d("0.1", &v), 1);
    assert_true(v == 0.1);
    assert_int_equal(parse_d("-2.5e-3", &v), 1);
    assert_true(v == -2.5e-3);
    assert_int_equal(parse_d("1e99", &v), 1);
    assert_true(fabs(v / 1e99 - 1.0) < 1e-15);
    assert_int_equal(parse_d("1000000.000001", &v), 1);
    assert_true(fabs(v - 1000000.000001) < 1e-9);
    const char *bad[] = {"", "nan", "inf", "1e", "1e999", " 1", "0x1", "1.2.3", "."};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(parse_d(bad[i], &v), 0);
    }
}

static void test_parse_int(void **state)
{
    (void)state;
    int32_t v;
    const struct {
        const char *s;
        int32_t want;
    } ok[] = {{"0", 0}, {"7", 7}, {"-7", -7}, {"+50", 50}, {"2147483647", INT32_MAX},
              {"-2147483648", INT32_MIN}, {"0000000001", 1}};
    for (unsigned i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        assert_int_equal(parse_i(ok[i].s, &v), 1);
        assert_int_equal(v, ok[i].want);
    }
    const char *bad[] = {"", "-", "+", "1.0", "1e3", " 1", "1 ", "0x10", "2147483648", "-2147483649",
                         "12345678901", "99999999999", "abc", "--1", "1-"};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        v = 99;
        assert_int_equal(parse_i(bad[i], &v), 0);
        assert_int_equal(v, 99);
    }
}

/* Formats into a buffer of `cap` bytes followed by a guard byte. */
static const char *fmt_fixed(float v, int decimals, size_t cap, int *overflow)
{
    static char mem[64];
    memset(mem, 0x5A, sizeof mem);
    struct text_buf t;
    text_init(&t, mem, cap);
    text_put_fixed(&t, v, decimals);
    assert_true((unsigned char)mem[cap] == 0x5A); /* never past cap */
    if (cap > 0) {
        assert_true(memchr(mem, '\0', cap) != NULL); /* always terminated */
        assert_int_equal(strlen(mem), t.len);
    }
    *overflow = t.overflow;
    return mem;
}

static void test_put_fixed(void **state)
{
    (void)state;
    const struct {
        float v;
        int d;
        const char *want;
    } cases[] = {{0.0f, 2, "0.00"},         {1.0f, 0, "1"},           {2.5f, 0, "3"},
                 {-2.5f, 0, "-3"},          {0.125f, 2, "0.13"},      {-0.125f, 2, "-0.13"},
                 {-0.004f, 2, "0.00"},      {-0.0f, 2, "0.00"},       {-0.4f, 0, "0"},
                 {359.996f, 2, "360.00"},   {9.9999f, 3, "10.000"},   {-12.5f, 1, "-12.5"},
                 {1.5f, 6, "1.500000"},     {0.000001f, 6, "0.000001"}, {123.456f, 2, "123.46"},
                 {-179.99f, 2, "-179.99"},  {123456792.0f, 0, "123456792"}, {999999936.0f, 1, "999999936.0"},
                 {1.25f, 7, "1.250000"},    {7.0f, -1, "7"},          {0.999f, 2, "1.00"}};
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int of;
        const char *s = fmt_fixed(cases[i].v, cases[i].d, 40, &of);
        if (strcmp(s, cases[i].want) != 0) {
            print_error("%g with %d: \"%s\", want \"%s\"\n", (double)cases[i].v, cases[i].d, s, cases[i].want);
        }
        assert_string_equal(s, cases[i].want);
        assert_int_equal(of, 0);
    }
}

static void test_put_fixed_rejects(void **state)
{
    (void)state;
    const float bad[] = {NAN, INFINITY, -INFINITY, 1e9f, -1e9f, 3e38f};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int of;
        const char *s = fmt_fixed(bad[i], 2, 40, &of);
        assert_int_equal(of, 1);
        assert_string_equal(s, "");
    }
}

static void test_tiny_buffers(void **state)
{
    (void)state;
    int of;
    const char *s = fmt_fixed(123.45f, 2, 4, &of);
    assert_int_equal(of, 1);
    assert_string_equal(s, "123");
    s = fmt_fixed(-1.5f, 1, 1, &of);
    assert_int_equal(of, 1);
    assert_string_equal(s, "");
    s = fmt_fixed(1.5f, 1, 4, &of); /* "1.5" exactly fits with its NUL */
    assert_int_equal(of, 0);
    assert_string_equal(s, "1.5");
    s = fmt_fixed(-1.5f, 1, 4, &of);
    assert_int_equal(of, 1);

    /* cap 0: nothing is ever written, not even the NUL. */
    char guard[2] = {0x5A, 0x5A};
    struct text_buf t;
    text_init(&t, guard, 0);
    assert_int_equal(t.overflow, 1);
    text_putc(&t, 'x');
    text_puts(&t, "abc");
    text_put_uint(&t, 12);
    assert_true(guard[0] == 0x5A);

    /* Every building function stops at cap − 1 and sets overflow once anything is lost. */
    char mem[9];
    memset(mem, 0x5A, sizeof mem);
    text_init(&t, mem, 8);
    text_puts(&t, "abcdef");
    assert_int_equal(t.overflow, 0);
    text_put_hex2(&t, 0xAB);
    assert_int_equal(t.overflow, 1);
    assert_string_equal(mem, "abcdefA");
    assert_true(mem[8] == 0x5A);
}

static void test_put_int_hex(void **state)
{
    (void)state;
    char mem[64];
    struct text_buf t;
    text_init(&t, mem, sizeof mem);
    text_put_int(&t, INT32_MIN);
    text_putc(&t, ' ');
    text_put_int(&t, INT32_MAX);
    text_putc(&t, ' ');
    text_put_uint(&t, UINT32_MAX);
    text_putc(&t, ' ');
    text_put_int(&t, 0);
    text_putc(&t, ' ');
    text_put_hex2(&t, 0x0A);
    text_put_hex2(&t, 0xFF);
    text_put_hex2(&t, 0x00);
    assert_string_equal(mem, "-2147483648 2147483647 4294967295 0 0AFF00");
    assert_int_equal(t.overflow, 0);
    assert_int_equal(t.len, strlen(mem));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_float_accepts), cmocka_unit_test(test_parse_float_rejects),
        cmocka_unit_test(test_parse_exact_length),  cmocka_unit_test(test_parse_double),
        cmocka_unit_test(test_parse_int),           cmocka_unit_test(test_put_fixed),
        cmocka_unit_test(test_put_fixed_rejects),   cmocka_unit_test(test_tiny_buffers),
        cmocka_unit_test(test_put_int_hex),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
