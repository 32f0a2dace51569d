/*
 * mounting.h — the 24 axis-aligned ways to mount the board in its carrier (ICD §5 SET,MOUNT).
 *
 * A mounting is named by the carrier-frame axes along which the compass's own X and Y axes
 * point (sx, sy ∈ {+X −X +Y −Y +Z −Z}, perpendicular). Its rotation R maps compass-frame
 * vectors to carrier-frame vectors: v_carrier = R · v_compass. Columns of R are the compass
 * axes in carrier coordinates: col0 = e(sx), col1 = e(sy), col2 = e(sx) × e(sy).
 *
 * Index table (0..23): index = 4·i(sx) + j, with i over the axis order +X −X +Y −Y +Z −Z and
 * j counting, in the same order, the axes perpendicular to sx. Index 0 is (+X, +Y), identity.
 */
#ifndef CALIB_MOUNTING_H
#define CALIB_MOUNTING_H

#include "calib/vec3.h"

#define MOUNTING_COUNT 24

/* Signed axis codes 0..5 in the order +X −X +Y −Y +Z −Z. */
enum mount_axis { MOUNT_PX = 0, MOUNT_NX, MOUNT_PY, MOUNT_NY, MOUNT_PZ, MOUNT_NZ };

/* Index of (sx, sy), or -1 when they are parallel or out of range. */
int mounting_index(enum mount_axis sx, enum mount_axis sy);
/* The pair for an index; returns 0 for an index out of range. */
int mounting_axes(int index, enum mount_axis *sx, enum mount_axis *sy);
/* Rotation of an index (identity for an index out of range). */
mat3f_t mounting_rotation(int index);
/* Unit vector of an axis code. */
vec3f_t mounting_axis_vector(enum mount_axis a);

#endif /* CALIB_MOUNTING_H */
