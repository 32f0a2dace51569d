/* The SPACE_POINTS session's points and their fold into the solve's moments
 * (cal_space_points.h). */
#include "firmware/cal_space_points.h"

void cal_space_points_init(struct cal_space_points *p)
{
    p->n = 0;
}

int cal_space_points_append(struct cal_space_points *p, vec3f_t mag_sensor_ut, vec3f_t acc_sensor_g)
{
    /* The ellipsoid accumulator's own test: a point it would refuse is refused here, as
     * when points were folded at once. */
    if (p->n >= CAL_SPACE_POINTS_MAX || !ellipsoid_sample_ok(mag_sensor_ut) || !vec3f_is_finite(acc_sensor_g)) {
        return -1;
    }
    p->mag_sensor_ut[p->n] = mag_sensor_ut;
    p->acc_sensor_g[p->n] = acc_sensor_g;
    p->n++;
    return 0;
}

void cal_space_points_fold(const struct cal_space_points *p, int from, int to, struct ellipsoid_acc *acc,
                           struct cal_rotation_acc_static *rot)
{
    for (int i = (from > 0 ? from : 0); i < to && i < p->n; i++) {
        (void)ellipsoid_acc_add(acc, p->mag_sensor_ut[i]);
        (void)cal_rotation_acc_static_add(rot, p->mag_sensor_ut[i], p->acc_sensor_g[i]);
    }
}

void cal_space_points_acc_offset_moments(const struct cal_space_points *p, struct cal_acc_offset_acc *out)
{
    cal_acc_offset_init(out);
    for (int i = 0; i < p->n; i++) {
        (void)cal_acc_offset_add(out, p->acc_sensor_g[i]);
    }
}
