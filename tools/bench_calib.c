/*
 * bench_calib — one SPACE_POINTS calibration (12 points) and one PLANE_CIRCLE solve on
 * synthetic data, for instruction counts:
 *   valgrind --tool=callgrind --toggle-collect=cal_space_solve ./bench_calib
 * and the same 12 points solved from the moments alone (what the firmware runs since
 * issue 10): --toggle-collect=cal_space_solve_moments.
 * Prints the result so the work cannot be optimised away. Argument: repetitions (1).
 */
#include <stdio.h>
#include <stdlib.h>

#include "calib/cal_plane.h"
#include "calib/cal_space.h"
#include "calib/cal_space_moments.h"
#include "space_case.h"

int main(int argc, char **argv)
{
    int reps = (argc > 1) ? atoi(argv[1]) : 1;
    struct synth_rng rng;
    synth_seed(&rng, 77);
    struct synth_ranges rg;
    synth_default_ranges(&rg);
    static struct space_case sc;
    synth_random_distortion(&rng, &rg, &sc.d);
    sc.d.noise_ut = 0.02;
    space_case_icosa(&sc, &rng, 0.0003, 0);
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    struct cal_result res;
    enum cal_reason r = CAL_OK;
    for (int i = 0; i < reps; i++) {
        r = cal_space_solve(&sc.acc, sc.buf.mag_ut, sc.buf.acc_g, sc.buf.n, &opt, &res);
    }
    printf("space: %s, M %.3f uT, rms %.4f uT, heading err %.3f deg\n", cal_reason_name(r),
           (double)res.quality.field_ut, (double)res.quality.residual_rms_ut,
           (double)res.quality.heading_error_deg);

    /* The same points through the moments: static rotation moments, the solve. */
    static struct cal_rotation_acc rot;
    cal_rotation_acc_init_static(&rot, 0.0f);
    for (int i = 0; i < sc.buf.n; i++) {
        cal_rotation_acc_add(&rot, sc.buf.mag_ut[i], sc.buf.acc_g[i]);
    }
    for (int i = 0; i < reps; i++) {
        r = cal_space_solve_moments(&sc.acc, &rot, &opt, 100.0f, &res);
    }
    printf("space from moments: %s, M %.3f uT, rms %.4f uT, heading err %.3f deg\n", cal_reason_name(r),
           (double)res.quality.field_ut, (double)res.quality.residual_rms_ut,
           (double)res.quality.heading_error_deg);

    /* Accumulating one sample (per-sample cost in SPACE_ROTATION). */
    struct ellipsoid_acc acc;
    ellipsoid_acc_init(&acc, 0.0f);
    for (int i = 0; i < 12; i++) {
        ellipsoid_acc_add(&acc, sc.buf.mag_ut[i]);
    }
    struct ellipse_acc eacc;
    ellipse_acc_init(&eacc, 0.0f);
    struct cal_point_buffer buf;
    cal_point_buffer_init_planar(&buf);
    for (int i = 0; i < 72; i++) {
        double c[3][3], b[3], g[3], m[3];
        synth_euler_to_c(5.0 * i, 0.0, 0.0, c);
        synth_body(&sc.d, c, b, g);
        synth_measure(&sc.d, b, 0.02, &rng, m);
        vec3f_t mf = vec3f((float)m[0], (float)m[1], (float)m[2]);
        ellipse_acc_add(&eacc, mf.x, mf.y);
        cal_point_buffer_offer(&buf, mf, vec3f((float)g[0], (float)g[1], (float)g[2]), 0.2f);
    }
    struct cal_plane_options popt;
    cal_plane_options_default(&popt);
    r = cal_plane_circle_solve(&eacc, buf.mag_ut, buf.acc_g, buf.n, &popt, &res);
    printf("plane circle: %s, %d points, H %.3f uT, acc count %d\n", cal_reason_name(r), buf.n,
           (double)res.quality.field_ut, acc.count);
    return 0;
}
