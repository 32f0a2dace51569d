/*
 * cal_plane.h — the plane modes of a calibration session (PLANE_CIRCLE, PLANE_POINTS):
 * near-level operation only. Points are kept as the levelled field (Mx2, My2, Mz2) in the
 * carrier frame; the 2-D correction found there is mapped back into the sensor-frame
 * eq. 8 parameters through the mounting rotation.
 */
#ifndef FIRMWARE_CAL_PLANE_H
#define FIRMWARE_CAL_PLANE_H

#include "firmware/cal_session.h"

/* One plane-circle sample. Returns 1 when the full turn is complete (auto END). */
int cal_plane_circle_sample(struct cal_session *s, vec3f_t mag_ut, vec3f_t acc_g, const mat3f_t *mount);
/* Solve a plane session into s->result. */
enum cal_reason cal_plane_solve(struct cal_session *s, const mat3f_t *mount);
/* Plane-specific parts of the pending record (deviation coefficients, level-only). */
void cal_plane_fill_pending(struct cal_session *s);

#endif
