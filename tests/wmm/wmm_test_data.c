/*
 * wmm_test_data.c - parse NOAA's whitespace-separated WMM test tables ('#' comments).
 */
#include "wmm_test_data.h"

#include <stdio.h>
#include <stdlib.h>

#define FIELDS_MAX 24

/* Split one line into numbers (strtod accepts "NaN"). Returns the count, -1 on junk. */
static int parse_numbers(const char *line, double *values, int max_values)
{
    int count = 0;
    const char *p = line;
    for (;;) {
        while (*p == ' ' || *p == '\t') {
            p++;
        }
        if (*p == '\0' || *p == '\n' || *p == '\r') {
            return count;
        }
        if (count == max_values) {
            return -1;
        }
        char *end;
        values[count] = strtod(p, &end);
        if (end == p) {
            return -1;
        }
        count++;
        p = end;
    }
}

/* Reads rows with at least min_fields numbers; fill() maps the fields to a row. */
static int read_table(const char *path, struct wmm_test_row *rows, size_t max_rows,
                      int min_fields, void (*fill)(const double *v, struct wmm_test_row *row))
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "cannot open %s\n", path);
        return -1;
    }
    char line[1024];
    size_t count = 0;
    int ok = 1;
    while (ok && fgets(line, sizeof line, f) != NULL) {
        if (line[0] == '#') {
            continue;
        }
        double v[FIELDS_MAX];
        const int n = parse_numbers(line, v, FIELDS_MAX);
        if (n == 0) {
            continue; /* blank line */
        }
        if (n < min_fields || count == max_rows) {
            fprintf(stderr, "%s: bad row %zu: %s", path, count + 1, line);
            ok = 0;
            break;
        }
        struct wmm_test_row row = {0};
        fill(v, &row);
        rows[count++] = row;
    }
    fclose(f);
    return ok ? (int)count : -1;
}

static void fill_test_values(const double *v, struct wmm_test_row *row)
{
    row->decimal_year = v[0];
    row->alt_km = v[1];
    row->lat_deg = v[2];
    row->lon_deg = v[3];
    row->x_nt = v[4];
    row->y_nt = v[5];
    row->z_nt = v[6];
    row->h_nt = v[7];
    row->f_nt = v[8];
    row->incl_deg = v[9];
    row->decl_deg = v[10];
    /* v[11] is grid variation */
    row->xdot_nt_per_yr = v[12];
    row->ydot_nt_per_yr = v[13];
    row->zdot_nt_per_yr = v[14];
}

static void fill_highprec(const double *v, struct wmm_test_row *row)
{
    row->decimal_year = v[0];
    row->alt_km = v[1];
    row->lat_deg = v[2];
    row->lon_deg = v[3];
    row->decl_deg = v[4];
    row->incl_deg = v[5];
    row->h_nt = v[6];
    row->x_nt = v[7];
    row->y_nt = v[8];
    row->z_nt = v[9];
    row->f_nt = v[10];
    row->xdot_nt_per_yr = v[14];
    row->ydot_nt_per_yr = v[15];
    row->zdot_nt_per_yr = v[16];
}

int wmm_read_test_values(const char *path, struct wmm_test_row *rows, size_t max_rows)
{
    return read_table(path, rows, max_rows, 19, fill_test_values);
}

int wmm_read_highprec_values(const char *path, struct wmm_test_row *rows, size_t max_rows)
{
    return read_table(path, rows, max_rows, 18, fill_highprec);
}

double wmm_test_wrap_lon(double lon_deg)
{
    while (lon_deg > 180.0) {
        lon_deg -= 360.0;
    }
    while (lon_deg <= -180.0) {
        lon_deg += 360.0;
    }
    return lon_deg;
}
