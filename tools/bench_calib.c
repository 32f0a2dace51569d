/*
 * bench_calib — one SPACE_POINTS calibration (12 points), one PLANE_CIRCLE solve and one
 * rolling-deck PLANE_CIRCLE solve (60 s turn at 50 Hz, ±10° roll, ±6° pitch) on synthetic
 * data, for instruction counts:
 *   valgrind --tool=callgrind --toggle-collect=cal_space_solve ./bench_calib
 * and the same 12 points solved from the moments alone (what the firmware runs since
 * issue 10): --toggle-collect=cal_space_solve_moments.
 *   valgrind --tool=callgrind --toggle-collect=cal_plane_deck_refine ./bench_calib
 * Prints the result so the work cannot be optimised away. Argument: repetitions (1).
 */
#include <stdio.h>
#include <math.h>
#include <stdlib.h>

#include "calib/attitude.h"
#include "calib/cal_plane.h"
#include "calib/cal_plane_deck.h"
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
    static struct cal_rotation_acc_static rot;
    cal_rotation_acc_static_init(&rot, 0.0f);
    for (int i = 0; i < sc.buf.n; i++) {
        cal_rotation_acc_static_add(&rot, sc.buf.mag_ut[i], sc.buf.acc_g[i]);
    }
    for (int i = 0; i < reps; i++) {
        r = cal_space_solve_moments(&sc.acc, &rot.h, &opt, 100.0f, &res);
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
    struct cal_circle_tracker tr;
    struct cal_plane_level_acc sums;
    struct cal_plane_turn turn;
    cal_circle_tracker_init(&tr);
    cal_plane_level_acc_init(&sums);
    for (int i = 0; i < 72; i++) {
        double c[3][3], b[3], g[3], m[3];
        synth_euler_to_c(5.0 * i, 0.0, 0.0, c);
        synth_body(&sc.d, c, b, g);
        synth_measure(&sc.d, b, 0.02, &rng, m);
        vec3f_t mf = vec3f((float)m[0], (float)m[1], (float)m[2]);
        ellipse_acc_add(&eacc, mf.x, mf.y);
        (void)cal_circle_tracker_add(&tr, mf.x, mf.y, 0.0f, 0.0f, CAL_PLANE_TILT_LIMIT_DEG);
        cal_plane_level_acc_add(&sums, mf, vec3f((float)g[0], (float)g[1], (float)g[2]));
    }
    cal_plane_turn_make(&tr.bins, &sums, tr.tilt_max_deg, &turn);
    struct cal_plane_options popt;
    cal_plane_options_default(&popt);
    r = cal_plane_circle_solve(&eacc, &turn, &popt, &res);
    printf("plane circle: %s, %d samples, H %.3f uT, acc count %d\n", cal_reason_name(r), eacc.count,
           (double)res.quality.field_ut, acc.count);

    /* Rolling deck: the session's sequence, 2-D start with the deck's limits, then the
     * deck fit on the ellipsoid and dip moments of every sample. */
    static struct ellipsoid_acc dmag;
    static struct cal_rotation_acc ddip;
    ellipse_acc_init(&eacc, 0.0f);
    ellipsoid_acc_init(&dmag, 0.0f);
    cal_rotation_acc_init(&ddip, 0.0f);
    cal_circle_tracker_init(&tr);
    cal_plane_level_acc_init(&sums);
    float tilt_sq = 0.0f, tilt_max = 0.0f;
    const int n_deck = 3000;
    for (int i = 0; i < n_deck; i++) {
        double t = i / 50.0, c[3][3], b[3], g[3], m[3];
        synth_euler_to_c(6.0 * t, 6.0 * sin(0.2 * 3.14159265 * t), 10.0 * sin(0.3 * 3.14159265 * t), c);
        synth_body(&sc.d, c, b, g);
        synth_measure(&sc.d, b, 0.03, &rng, m);
        vec3f_t mf = vec3f((float)m[0], (float)m[1], (float)m[2]), gf = vec3f((float)g[0], (float)g[1], (float)g[2]);
        struct attitude att;
        attitude_compute(gf, mf, &att);
        ellipse_acc_add(&eacc, att.level_mag.x, att.level_mag.y);
        ellipsoid_acc_add(&dmag, mf);
        cal_rotation_acc_add(&ddip, mf, gf);
        (void)cal_circle_tracker_add(&tr, att.level_mag.x, att.level_mag.y, att.pitch_deg, att.roll_deg,
                                     CAL_DECK_TILT_LIMIT_DEG);
        cal_plane_level_acc_add(&sums, mf, gf);
        tilt_sq += att.pitch_deg * att.pitch_deg + att.roll_deg * att.roll_deg;
        tilt_max = fmaxf(tilt_max, fmaxf(fabsf(att.pitch_deg), fabsf(att.roll_deg)));
    }
    popt.tilt_limit_deg = CAL_DECK_TILT_LIMIT_DEG;
    popt.max_residual_pct = 10.0f;
    popt.circle_max_gap_deg = 360.0f;
    struct cal_deck_info info;
    cal_plane_turn_make(&tr.bins, &sums, tilt_max, &turn);
    r = cal_plane_circle_solve(&eacc, &turn, &popt, &res);
    if (r == CAL_OK) {
        r = cal_plane_deck_refine(&dmag, &ddip, &turn, 0, sqrtf(tilt_sq / (float)n_deck),
                                  tilt_max, 2.0f, 90.0f, &res, &info);
    }
    printf("plane deck: %s, hz %.3f uT (true %.3f), couplings %d, rotation %d, sigma %.3f deg\n",
           cal_reason_name(r), (double)res.hard_iron_ut.z, sc.d.h[2], info.couplings_fitted,
           info.rotation_fitted, (double)info.heading_sigma_deg);
    return 0;
}
