/*
 * test_wmm_date.c - wmm_date_to_decimal_year(): WMM convention, leap years, validation.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "calib/wmm.h"

static void test_known_dates(void **state)
{
    (void)state;
    float y = 0.0f;
    assert_int_equal(wmm_date_to_decimal_year(2025, 1, 1, &y), WMM_OK);
    assert_true(y == 2025.0f);
    assert_int_equal(wmm_date_to_decimal_year(2025, 12, 31, &y), WMM_OK);
    assert_float_equal(y, 2025.0f + 364.0f / 365.0f, 1e-4f);
    /* 2028 is a leap year: 1 July is day 183 of 366. */
    assert_int_equal(wmm_date_to_decimal_year(2028, 7, 1, &y), WMM_OK);
    assert_float_equal(y, 2028.0f + 182.0f / 366.0f, 1e-4f);
    /* 2027: 2 July is day 183 of 365 -> 2027.4986, just before the table's 2027.5. */
    assert_int_equal(wmm_date_to_decimal_year(2027, 7, 2, &y), WMM_OK);
    assert_float_equal(y, 2027.0f + 182.0f / 365.0f, 1e-4f);
}

static void test_leap_rules(void **state)
{
    (void)state;
    float y = -1.0f;
    assert_int_equal(wmm_date_to_decimal_year(2025, 2, 29, &y), WMM_ERR_INPUT);
    assert_true(y == -1.0f); /* untouched on error */
    assert_int_equal(wmm_date_to_decimal_year(2028, 2, 29, &y), WMM_OK);
    assert_float_equal(y, 2028.0f + 59.0f / 366.0f, 1e-4f);
    assert_int_equal(wmm_date_to_decimal_year(2000, 2, 29, &y), WMM_OK); /* divisible by 400 */
    assert_int_equal(wmm_date_to_decimal_year(2100, 2, 29, &y), WMM_ERR_INPUT); /* by 100 */
    assert_int_equal(wmm_date_to_decimal_year(1900, 2, 29, &y), WMM_ERR_INPUT);
}

static void test_rejects_invalid(void **state)
{
    (void)state;
    float y = -1.0f;
    const int bad[][3] = {{2025, 0, 1},  {2025, 13, 1}, {2025, 1, 0},  {2025, 1, 32},
                          {2025, 4, 31}, {2025, 6, 31}, {2025, 9, 31}, {2025, 11, 31},
                          {1899, 12, 31}, {2101, 1, 1}, {2025, -1, 5}, {2025, 5, -3}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(wmm_date_to_decimal_year(bad[i][0], bad[i][1], bad[i][2], &y),
                         WMM_ERR_INPUT);
    }
    assert_true(y == -1.0f);
    assert_int_equal(wmm_date_to_decimal_year(2025, 1, 1, NULL), WMM_ERR_INPUT);
    assert_int_equal(wmm_date_to_decimal_year(1900, 1, 1, &y), WMM_OK);
    assert_int_equal(wmm_date_to_decimal_year(2100, 12, 31, &y), WMM_OK);
}

/* Every day of 1900..2100, tried as month 1..12 x day 1..31: the accepted ones, counted in
 * order, must number 365 or 366 per the Gregorian rule and map to year + (k - 1) / N. */
static void test_every_day_enumerated(void **state)
{
    (void)state;
    for (int year = WMM_YEAR_MIN; year <= WMM_YEAR_MAX; year++) {
        const int leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
        const int days_in_year = leap ? 366 : 365;
        int k = 0;
        float previous = 0.0f;
        for (int month = 1; month <= 12; month++) {
            for (int day = 1; day <= 31; day++) {
                float y;
                if (wmm_date_to_decimal_year(year, month, day, &y) != WMM_OK) {
                    continue;
                }
                k++;
                const double expected = year + (double)(k - 1) / days_in_year;
                assert_true(y - expected < 2e-4 && expected - y < 2e-4);
                if (k > 1) {
                    assert_true(y > previous);
                }
                previous = y;
            }
        }
        assert_int_equal(k, days_in_year);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_dates),
        cmocka_unit_test(test_leap_rules),
        cmocka_unit_test(test_rejects_invalid),
        cmocka_unit_test(test_every_day_enumerated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
