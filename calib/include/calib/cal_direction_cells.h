/*
 * cal_direction_cells.h — coverage of the sphere in O(1): which of the 24 equal-area cells
 * (cal_coverage.h) the field directions have hit, as a bitmask, without keeping the samples.
 *
 * A direction is taken about the centre of the bounding box of every sample so far (the
 * best estimate of the hard iron before the solve), at the time it arrives. Continuous
 * modes pass recentre_ut > 0: when the box centre has moved that far since the mask was
 * started, the mask restarts (early samples binned about a poor centre would otherwise
 * count cells they did not visit); the many samples that follow refill it. Point modes pass
 * 0 (every point counts once, about the centre of the points before it).
 */
#ifndef CALIB_CAL_DIRECTION_CELLS_H
#define CALIB_CAL_DIRECTION_CELLS_H

#include <stdint.h>

#include "calib/vec3.h"

struct cal_direction_cells {
    uint32_t mask;            /* bit c: sphere cell c hit */
    vec3f_t box_min_ut, box_max_ut;
    vec3f_t mask_centre_ut;   /* box centre when the mask was (re)started */
    int n;                    /* samples added */
};

void cal_direction_cells_init(struct cal_direction_cells *c);
/* Add one field sample (µT, any frame used consistently). Non-finite: ignored. O(1). */
void cal_direction_cells_add(struct cal_direction_cells *c, vec3f_t m_ut, float recentre_ut);
/* Cells hit, in % of 24. O(1). */
float cal_direction_cells_pct(const struct cal_direction_cells *c);

#endif /* CALIB_CAL_DIRECTION_CELLS_H */
