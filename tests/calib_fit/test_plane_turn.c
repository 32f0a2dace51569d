/* Issue 10 part 3: what a PLANE_CIRCLE turn keeps instead of points (cal_plane_turn.h),
 * against answers computed independently: the heading bins against holes cut into a
 * synthetic turn (the hole's size is known by construction), the figures from the moments
 * against the same sums taken in double precision over the samples themselves. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>

#include "calib/cal_plane.h"
#include "calib/cal_plane_turn.h"
#include "synth.h"

#define PI_D 3.14159265358979323846

static void bins_fill_and_gap_by_hand(void **state)
{
    (void)state;
    struct cal_turn_bins b;
    cal_turn_bins_init(&b);
    assert_float_equal(cal_turn_bins_gap_deg(&b), 360.0f, 0.0f);
    assert_float_equal(cal_turn_bins_coverage_pct(&b), 0.0f, 0.0f);
    /* [10, 100]: centres 12.5 … 97.5, 18 bins; the rest, 270°, is the gap. */
    cal_turn_bins_fill(&b, 10.0f, 100.0f);
    assert_float_equal(cal_turn_bins_coverage_pct(&b), 100.0f * 18.0f / 72.0f, 1e-4f);
    assert_float_equal(cal_turn_bins_gap_deg(&b), 270.0f, 0.0f);
    /* Across north and negative angles: [-20, 7.6] = centres -17.5 … 7.5, bins 68..71, 0, 1,
     * which join bins 2..19: 24 bins filled, the other 48 (240°) one gap. */
    cal_turn_bins_fill(&b, -20.0f, 7.6f);
    assert_float_equal(cal_turn_bins_gap_deg(&b), 240.0f, 0.0f);
    /* A full revolution anywhere fills everything. */
    cal_turn_bins_fill(&b, 1000.0f, 1360.0f);
    assert_float_equal(cal_turn_bins_gap_deg(&b), 0.0f, 0.0f);
    assert_float_equal(cal_turn_bins_coverage_pct(&b), 100.0f, 0.0f);
    /* Garbage is ignored. */
    struct cal_turn_bins c;
    cal_turn_bins_init(&c);
    cal_turn_bins_fill(&c, NAN, 10.0f);
    cal_turn_bins_fill(&c, 10.0f, 5.0f);
    cal_turn_bins_fill(&c, -INFINITY, INFINITY);
    assert_float_equal(cal_turn_bins_gap_deg(&c), 360.0f, 0.0f);
}

/* A level turn of the levelled field, radius r about a hard iron larger than the field,
 * 1° of heading per sample from 0 to end_deg; samples with heading in [hole_lo, hole_hi)
 * are missing (hole_lo = hole_hi: none). */
static float turn_gap_deg(float r_ut, float end_deg, float hole_lo, float hole_hi, int *too_fast)
{
    struct cal_circle_tracker t;
    cal_circle_tracker_init(&t);
    for (int i = 0; i <= (int)end_deg; i++) {
        float h = (float)i;
        if (h >= hole_lo && h < hole_hi) {
            continue;
        }
        float a = -h * (float)(PI_D / 180.0);   /* the field turns against the heading */
        (void)cal_circle_tracker_add(&t, 35.0f + r_ut * cosf(a), -10.0f + 0.9f * r_ut * sinf(a), 0.2f, -0.3f, 15.0f);
    }
    *too_fast = t.too_fast;
    return cal_turn_bins_gap_deg(&t.bins);
}

static void turn_gaps_against_construction(void **state)
{
    (void)state;
    int fast;
    /* Full turns (as far as the tracker needs to call the turn complete): no gap, on a
     * strong and on the weakest usable horizontal field (5 µT: a chord of 2 µT is 23° of
     * turn, and the tracker lags by about two chords). */
    assert_true(turn_gap_deg(20.0f, 365.0f, 0.0f, 0.0f, &fast) <= 0.0f);
    assert_true(turn_gap_deg(5.0f, 410.0f, 0.0f, 0.0f, &fast) <= 0.0f);
    /* ... and at 370° on the weak field the last 1.5 chords are not yet in: 15°. */
    assert_true(turn_gap_deg(5.0f, 370.0f, 0.0f, 0.0f, &fast) <= 25.0f);
    /* Turns ended short: the gap is what is missing (one bin and one chord of slack). */
    const float ends[] = {330.0f, 340.0f, 300.0f, 180.0f};
    for (int k = 0; k < 4; k++) {
        float gap = turn_gap_deg(20.0f, ends[k], 0.0f, 0.0f, &fast);
        printf("turn to %.0f: gap %.1f (truth %.0f)\n", (double)ends[k], (double)gap, 360.0 - ends[k]);
        assert_true(fabsf(gap - (360.0f - ends[k])) <= 10.0f);
    }
    /* A 60° hole (samples missing there): the chord across it is a long secant that
     * turns by only half the hole, fills nothing, and the gap is the hole's (plus a bin
     * and a chord). The tracker does not call it too fast (the turn per sample since the
     * last anchor is moderate): the gap is what refuses it. */
    float gap = turn_gap_deg(20.0f, 365.0f, 100.0f, 160.0f, &fast);
    printf("60 deg hole: gap %.1f, too fast %d\n", (double)gap, fast);
    assert_true(gap >= 55.0f && gap <= 75.0f);
    /* 40° and 20°: holes still, of their size. */
    gap = turn_gap_deg(20.0f, 365.0f, 200.0f, 240.0f, &fast);
    printf("40 deg hole: gap %.1f\n", (double)gap);
    assert_true(gap > 30.0f && gap <= 55.0f);
    gap = turn_gap_deg(20.0f, 365.0f, 200.0f, 220.0f, &fast);
    printf("20 deg hole: gap %.1f\n", (double)gap);
    assert_true(gap >= 15.0f && gap <= 35.0f);
    /* The same 40° hole on the weakest field: a chord is 23° there, and the chords on
     * either side of the hole lose part of theirs: larger, never smaller. */
    gap = turn_gap_deg(5.0f, 410.0f, 200.0f, 240.0f, &fast);
    printf("40 deg hole, 5 uT: gap %.1f\n", (double)gap);
    assert_true(gap >= 40.0f && gap <= 100.0f);
}

/* Direct double sums over the samples: the independent answers. */
static void ellipse_residual_against_samples(void **state)
{
    (void)state;
    const double noise[] = {0.03, 0.3, 1.5};
    for (int k = 0; k < 3; k++) {
        struct synth_rng rng;
        synth_seed(&rng, 70 + (unsigned)k);
        struct ellipse_acc acc;
        ellipse_acc_init(&acc, 0.0f);
        static float px[3000], py[3000];
        for (int i = 0; i < 3000; i++) {
            double a = 2.0 * PI_D * i / 1500.0;
            double x = 21.0 * cos(a) + 3.0 * sin(a), y = 2.0 * cos(a) + 17.0 * sin(a);
            px[i] = (float)(x + 31.0 + noise[k] * synth_gauss(&rng));
            py[i] = (float)(y - 24.0 + noise[k] * synth_gauss(&rng));
            assert_int_equal(ellipse_acc_add(&acc, px[i], py[i]), CAL_OK);
        }
        struct ellipse_solution sol;
        assert_int_equal(ellipse_fit_solve(&acc, &sol), CAL_OK);
        double ss = 0.0;
        for (int i = 0; i < 3000; i++) {
            double dx = px[i] - sol.hard_x_ut, dy = py[i] - sol.hard_y_ut;
            double x = sol.w[0][0] * dx + sol.w[0][1] * dy, y = sol.w[1][0] * dx + sol.w[1][1] * dy;
            double r = hypot(x, y) - sol.radius_ut;
            ss += r * r;
        }
        double direct = sqrt(ss / 3000.0);
        float moments = cal_ellipse_residual_rms_ut(&acc, &sol);
        printf("noise %.2f: residual direct %.5f, from the moments %.5f uT\n", noise[k], direct, (double)moments);
        /* First order in r/R: the relative difference is ~ r/(2R). */
        assert_true(fabs(moments - direct) <= 0.01 * direct + 0.002);
    }
}

static void field_and_vertical_against_samples(void **state)
{
    (void)state;
    struct synth_rng rng;
    synth_seed(&rng, 91);
    static struct ellipsoid_acc mag;
    static struct cal_rotation_acc dip;
    struct cal_plane_level_acc level;
    ellipsoid_acc_init(&mag, 0.0f);
    cal_rotation_acc_init(&dip, 0.0f);
    cal_plane_level_acc_init(&level);
    /* A correction that is not the inverse of the distortion (the sums must hold for any). */
    struct onsite_params p;
    p.a = (mat3f_t){{{1.04f, 0.03f, -0.02f}, {-0.01f, 0.97f, 0.05f}, {0.02f, -0.04f, 1.01f}}};
    p.c = vec3f(-12.0f, 7.5f, -3.0f);
    double sum_b2 = 0.0, sum_v = 0.0, sum_v2 = 0.0, sum_gm = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; i++) {
        double heading = 0.3 * i, roll = 12.0 * sin(0.05 * i), pitch = 7.0 * sin(0.031 * i);
        double c[3][3];
        synth_euler_to_c(heading, pitch, roll, c);
        /* Field 48 µT at 60° dip, hard iron (10, -6, 4), plus noise. */
        double nf[3] = {24.0, 0.0, 41.569};
        double m[3], g[3];
        for (int a = 0; a < 3; a++) {
            m[a] = c[0][a] * nf[0] + c[1][a] * nf[1] + c[2][a] * nf[2] + 0.05 * synth_gauss(&rng);
            g[a] = c[2][a] * (1.0 + 0.01 * synth_gauss(&rng));
        }
        m[0] += 10.0;
        m[1] -= 6.0;
        m[2] += 4.0;
        vec3f_t mf = vec3f((float)m[0], (float)m[1], (float)m[2]), gf = vec3f((float)g[0], (float)g[1], (float)g[2]);
        assert_int_equal(ellipsoid_acc_add(&mag, mf), CAL_OK);
        assert_int_equal(cal_rotation_acc_add(&dip, mf, gf), CAL_OK);
        cal_plane_level_acc_add(&level, mf, gf);
        /* The same in double, from the float vectors the accumulators saw. */
        double b[3], gn = sqrt((double)gf.x * gf.x + (double)gf.y * gf.y + (double)gf.z * gf.z);
        double mv[3] = {mf.x, mf.y, mf.z}, gv[3] = {gf.x / gn, gf.y / gn, gf.z / gn};
        double pc[3] = {p.c.x, p.c.y, p.c.z};
        double v = 0.0, gm = 0.0;
        for (int r = 0; r < 3; r++) {
            b[r] = pc[r];
            for (int q = 0; q < 3; q++) {
                b[r] += (double)p.a.m[r][q] * mv[q];
            }
            v += gv[r] * b[r];
            gm += gv[r] * mv[r];
        }
        sum_b2 += b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
        sum_v += v;
        sum_v2 += v * v;
        sum_gm += gm;
    }
    double mean_b2 = sum_b2 / n, mean_v = sum_v / n, var_v = sum_v2 / n - mean_v * mean_v;
    float mb2 = cal_plane_mean_field_sq_ut2(&mag, &p), mv, vv;
    assert_int_equal(cal_plane_vertical_stats(&dip, &p, &mv, &vv), 0);
    printf("mean |b|^2 %.3f / %.3f, vertical mean %.4f / %.4f, var %.4f / %.4f\n", mean_b2, (double)mb2, mean_v,
           (double)mv, var_v, (double)vv);
    assert_true(fabs(mb2 - mean_b2) <= 2e-4 * mean_b2);
    assert_true(fabs(mv - mean_v) <= 1e-3);
    assert_true(var_v > 0.3);   /* the tilts make it a real test */
    assert_true(fabs(vv - var_v) <= 1e-3 * var_v);
    struct cal_turn_bins bins;
    cal_turn_bins_init(&bins);
    struct cal_plane_turn turn;
    cal_plane_turn_make(&bins, &level, 3.0f, &turn);
    assert_int_equal(turn.n, n);
    assert_true(fabs(turn.mean_vert_ut - sum_gm / n) <= 1e-3);
    assert_float_equal(turn.tilt_max_deg, 3.0f, 0.0f);
    assert_float_equal(turn.gap_deg, 360.0f, 0.0f);
    /* Too little: refused, not garbage (a static accumulator is another type now). */
    struct cal_rotation_acc empty;
    cal_rotation_acc_init(&empty, 0.0f);
    assert_int_equal(cal_plane_vertical_stats(&empty, &p, &mv, &vv), -1);
    assert_true(isnan(mv) && isnan(vv));
    struct ellipsoid_acc none;
    ellipsoid_acc_init(&none, 0.0f);
    assert_true(isnan(cal_plane_mean_field_sq_ut2(&none, &p)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bins_fill_and_gap_by_hand),
        cmocka_unit_test(turn_gaps_against_construction),
        cmocka_unit_test(ellipse_residual_against_samples),
        cmocka_unit_test(field_and_vertical_against_samples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
