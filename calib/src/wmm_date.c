/*
 * wmm_date.c - calendar date to the decimal year the World Magnetic Model takes.
 */
#include <stddef.h>

#include "calib/wmm.h"

static int is_leap_year(int year)
{
    return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
}

int wmm_date_to_decimal_year(int year, int month, int day, float *out_year)
{
    static const unsigned char days_in_month[12] = {31, 28, 31, 30, 31, 30,
                                                    31, 31, 30, 31, 30, 31};
    if (out_year == NULL || year < WMM_YEAR_MIN || year > WMM_YEAR_MAX || month < 1 || month > 12) {
        return WMM_ERR_INPUT;
    }
    const int leap = is_leap_year(year);
    const int month_days = days_in_month[month - 1] + ((month == 2 && leap) ? 1 : 0);
    if (day < 1 || day > month_days) {
        return WMM_ERR_INPUT;
    }

    int day_of_year = day;
    for (int i = 0; i < month - 1; i++) {
        day_of_year += days_in_month[i];
    }
    if (month > 2 && leap) {
        day_of_year += 1;
    }
    const int days_in_year = leap ? 366 : 365;
    /* WMM convention: 1 January is year + 0. */
    *out_year = (float)year + (float)(day_of_year - 1) / (float)days_in_year;
    return WMM_OK;
}
