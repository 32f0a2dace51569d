/* Sphere-cell coverage and the coverage-balanced retained-point buffer. */
#include "calib/cal_coverage.h"

#include <math.h>
#include <string.h>

#define PI_F 3.14159265358979f

int cal_sphere_cell(vec3f_t dir)
{
    float n = vec3f_is_finite(dir) ? vec3f_norm(dir) : 0.0f;
    if (!(n > 0.0f) || !isfinite(n)) {
        return -1;
    }
    float z = dir.z / n;
    int band = (int)((z + 1.0f) * 2.0f);
    band = (band < 0) ? 0 : (band > 3 ? 3 : band);
    float lon = atan2f(dir.y, dir.x);   /* (-pi, pi] */
    int sector = (int)((lon + PI_F) * (6.0f / (2.0f * PI_F)));
    sector = (sector < 0) ? 0 : (sector > 5 ? 5 : sector);
    return band * 6 + sector;
}

float cal_sphere_coverage_pct(const vec3f_t *dir, int n)
{
    unsigned long mask = 0;
    int hit = 0;
    for (int i = 0; i < n; i++) {
        int c = cal_sphere_cell(dir[i]);
        if (c >= 0 && !(mask & (1ul << c))) {
            mask |= 1ul << c;
            hit++;
        }
    }
    return 100.0f * (float)hit / (float)CAL_SPHERE_CELLS;
}

float cal_sphere_coverage_corrected_pct(const mat3f_t *w, vec3f_t h, const vec3f_t *m, int n)
{
    unsigned long mask = 0;
    int hit = 0;
    for (int i = 0; i < n; i++) {
        int c = cal_sphere_cell(mat3f_mul_vec(w, vec3f_sub(m[i], h)));
        if (c >= 0 && !(mask & (1ul << c))) {
            mask |= 1ul << c;
            hit++;
        }
    }
    return 100.0f * (float)hit / (float)CAL_SPHERE_CELLS;
}

void cal_point_buffer_init(struct cal_point_buffer *buf)
{
    memset(buf, 0, sizeof(*buf));
}

void cal_point_buffer_init_planar(struct cal_point_buffer *buf)
{
    memset(buf, 0, sizeof(*buf));
    buf->planar = 1;
}

static int cell_of(const struct cal_point_buffer *buf, vec3f_t m)
{
    vec3f_t d = vec3f_sub(m, buf->centre_ut);
    if (!buf->planar) {
        return cal_sphere_cell(d);
    }
    if (!(d.x != 0.0f || d.y != 0.0f)) {
        return -1;
    }
    int s = (int)((atan2f(d.y, d.x) + PI_F) * ((float)CAL_SPHERE_CELLS / (2.0f * PI_F)));
    return (s < 0) ? 0 : (s >= CAL_SPHERE_CELLS ? CAL_SPHERE_CELLS - 1 : s);
}

int cal_point_buffer_append(struct cal_point_buffer *buf, vec3f_t mag_ut, vec3f_t acc_g)
{
    if (buf->n >= CAL_POINT_BUFFER_MAX || !vec3f_is_finite(mag_ut) || !vec3f_is_finite(acc_g)) {
        return -1;
    }
    buf->mag_ut[buf->n] = mag_ut;
    buf->acc_g[buf->n] = acc_g;
    buf->cell[buf->n] = -1;
    buf->n++;
    buf->offered++;
    return 0;
}

static void recount_cells(struct cal_point_buffer *buf)
{
    memset(buf->cell_count, 0, sizeof(buf->cell_count));
    for (int i = 0; i < buf->n; i++) {
        int c = cell_of(buf, buf->mag_ut[i]);
        buf->cell[i] = (signed char)c;
        if (c >= 0) {
            buf->cell_count[c]++;
        }
    }
}

int cal_point_buffer_offer(struct cal_point_buffer *buf, vec3f_t mag_ut, vec3f_t acc_g,
                           float min_sep_ut)
{
    if (!vec3f_is_finite(mag_ut) || !vec3f_is_finite(acc_g)) {
        return -1;
    }
    if (buf->offered == 0) {
        buf->box_min_ut = mag_ut;
        buf->box_max_ut = mag_ut;
        buf->centre_ut = mag_ut;
    }
    buf->offered++;
    buf->box_min_ut = vec3f(fminf(buf->box_min_ut.x, mag_ut.x), fminf(buf->box_min_ut.y, mag_ut.y),
                            fminf(buf->box_min_ut.z, mag_ut.z));
    buf->box_max_ut = vec3f(fmaxf(buf->box_max_ut.x, mag_ut.x), fmaxf(buf->box_max_ut.y, mag_ut.y),
                            fmaxf(buf->box_max_ut.z, mag_ut.z));
    vec3f_t centre = vec3f_scale(vec3f_add(buf->box_min_ut, buf->box_max_ut), 0.5f);
    if (vec3f_norm(vec3f_sub(centre, buf->centre_ut)) > min_sep_ut) {
        buf->centre_ut = centre;
        recount_cells(buf);
    }
    if (buf->n > 0 && vec3f_norm(vec3f_sub(mag_ut, buf->mag_ut[buf->n - 1])) < min_sep_ut) {
        return 0;
    }
    int cell = cell_of(buf, mag_ut);
    int slot;
    if (buf->n < CAL_POINT_BUFFER_MAX) {
        slot = buf->n++;
    } else {
        int fullest = 0;
        for (int c = 1; c < CAL_SPHERE_CELLS; c++) {
            if (buf->cell_count[c] > buf->cell_count[fullest]) {
                fullest = c;
            }
        }
        int mine = (cell >= 0) ? buf->cell_count[cell] : 255;
        if (mine + 2 > buf->cell_count[fullest]) {
            return 0;
        }
        slot = -1;
        for (int i = 0; i < buf->n && slot < 0; i++) {
            if (buf->cell[i] == fullest) {
                slot = i;
            }
        }
        if (slot < 0) {
            return 0;
        }
        buf->cell_count[fullest]--;
        /* Keep "last kept" at the end for the decimation test: move the slot's point
         * there and put the new one last. */
        buf->mag_ut[slot] = buf->mag_ut[buf->n - 1];
        buf->acc_g[slot] = buf->acc_g[buf->n - 1];
        buf->cell[slot] = buf->cell[buf->n - 1];
        slot = buf->n - 1;
    }
    buf->mag_ut[slot] = mag_ut;
    buf->acc_g[slot] = acc_g;
    buf->cell[slot] = (signed char)cell;
    if (cell >= 0) {
        buf->cell_count[cell]++;
    }
    return 1;
}
