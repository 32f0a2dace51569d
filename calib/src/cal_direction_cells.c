/* Sphere-cell occupancy about the running bounding-box centre (cal_direction_cells.h). */
#include "calib/cal_direction_cells.h"
#include "calib/cal_coverage.h"

#include <math.h>
#include <string.h>

void cal_direction_cells_init(struct cal_direction_cells *c)
{
    memset(c, 0, sizeof *c);
}

void cal_direction_cells_add(struct cal_direction_cells *c, vec3f_t m, float recentre_ut)
{
    if (!vec3f_is_finite(m)) {
        return;
    }
    if (c->n == 0) {
        c->box_min_ut = m;
        c->box_max_ut = m;
        c->mask_centre_ut = m;
    } else {
        c->box_min_ut = vec3f(fminf(c->box_min_ut.x, m.x), fminf(c->box_min_ut.y, m.y), fminf(c->box_min_ut.z, m.z));
        c->box_max_ut = vec3f(fmaxf(c->box_max_ut.x, m.x), fmaxf(c->box_max_ut.y, m.y), fmaxf(c->box_max_ut.z, m.z));
    }
    c->n++;
    vec3f_t centre = vec3f_scale(vec3f_add(c->box_min_ut, c->box_max_ut), 0.5f);
    if (recentre_ut > 0.0f && vec3f_norm(vec3f_sub(centre, c->mask_centre_ut)) > recentre_ut) {
        c->mask = 0;
        c->mask_centre_ut = centre;
    }
    int cell = cal_sphere_cell(vec3f_sub(m, centre));
    if (cell >= 0 && cell < CAL_SPHERE_CELLS) {
        c->mask |= (uint32_t)1u << (unsigned)cell;
    }
}

float cal_direction_cells_pct(const struct cal_direction_cells *c)
{
    int hit = 0;
    for (uint32_t m = c->mask; m != 0u; m &= m - 1u) {
        hit++;
    }
    return 100.0f * (float)hit / (float)CAL_SPHERE_CELLS;
}
