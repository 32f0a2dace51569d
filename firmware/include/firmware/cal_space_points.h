/*
 * cal_space_points.h — the SPACE_POINTS session's points (issue 10 part 3).
 *
 * A SPACE_POINTS point is one static 1 s capture, not a sample: the session keeps at most
 * CAL_SPACE_POINTS_MAX of them (factory-corrected sensor frame: field µT, gravity g) and
 * folds them into the solve's accumulators at END, in the order they were taken. The
 * folded accumulators are bit for bit the ones the session used to update per POINT, so
 * the solve (cal_space_moments.h) is unchanged; what moves is the 21-column static
 * rotation moments (1 072 B) out of the collection state, into solve-time memory.
 */
#ifndef FIRMWARE_CAL_SPACE_POINTS_H
#define FIRMWARE_CAL_SPACE_POINTS_H

#include "calib/cal_acc_offset.h"
#include "calib/cal_rotation_acc.h"
#include "calib/ellipsoid_fit.h"
#include "calib/vec3.h"

/* Twice the 12 the ICD asks for; a further CAL,POINT is refused (ERR,6,POINT_BUFFER_FULL).
 * 24 × 24 B = 576 B. */
#define CAL_SPACE_POINTS_MAX 24

struct cal_space_points {
    int n;
    vec3f_t mag_sensor_ut[CAL_SPACE_POINTS_MAX];
    vec3f_t acc_sensor_g[CAL_SPACE_POINTS_MAX];
};

void cal_space_points_init(struct cal_space_points *p);
/* Keep one point. Returns 0, or -1 (full, or a field the ellipsoid accumulator would
 * refuse: not finite or beyond ELLIPSOID_MAX_SAMPLE_UT; gravity not finite; unchanged). */
int cal_space_points_append(struct cal_space_points *p, vec3f_t mag_sensor_ut, vec3f_t acc_sensor_g);
/* Fold points [from, to) into the ellipsoid and the static rotation accumulators, as the
 * session once did per POINT (a rotation sample refused by its own checks is left out
 * of the rotation only). O(to − from) × (10 + 21)-column Givens rows. */
void cal_space_points_fold(const struct cal_space_points *p, int from, int to, struct ellipsoid_acc *acc,
                           struct cal_rotation_acc_static *rot);
/* Gravity moments of every point (the accelerometer's offset, cal_acc_offset.h). */
void cal_space_points_acc_offset_moments(const struct cal_space_points *p, struct cal_acc_offset_acc *out);

#endif
