/* angle_tracker / attitude_estimator against cases with known answers: a constant-rate turn
 * (zero lag, the rate exactly), a step (a restart, no overshoot), the wrap at 0/360, rest with
 * white noise (variance reduction against the least-squares theory: sigma^2/n for the mean
 * the rest output becomes, 12 sigma^2/(n(n^2-1) dt^2) for the slope), and gaps. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "calib/angle_tracker.h"
#include "calib/attitude_estimator.h"

static const struct angle_tracker_tuning TUNE = {2.0f, 5.0f};
#define DT 0.02f

/* Deterministic N(0,1) by Box-Muller on a 64-bit LCG (no library dependence). */
static uint64_t rng = 88172645463325252ull;
static double uniform(void)
{
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    return ((double)(rng >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void)
{
    return sqrt(-2.0 * log(uniform())) * cos(6.283185307179586 * uniform());
}

static double wrap180(double d)
{
    d = fmod(d + 180.0, 360.0);
    return (d < 0 ? d + 360.0 : d) - 180.0;
}

/* Constant 20 deg/s from 350 deg across 0/360, noise-free: after the window starts the
 * estimate is the truth at the latest sample (no lag) and the rate 20 deg/s. */
static void test_constant_rate_turn_no_lag_across_wrap(void **state)
{
    (void)state;
    struct angle_tracker t;
    angle_tracker_reset(&t, ANGLE_WRAP_360);
    for (int k = 0; k < 500; k++) {
        double truth = fmod(350.0 + 20.0 * DT * k, 360.0);
        angle_tracker_update(&t, &TUNE, DT, (float)truth);
        if (k >= 10) {
            assert_true(fabs(wrap180(t.out_deg - truth)) < 2e-3);
            assert_true(fabs(t.rate_dps - 20.0f) < 0.02f);
        }
        assert_true(t.out_deg >= 0.0f && t.out_deg < 360.0f);
    }
}

/* A rate of 0.6 deg/s (below the noise level of no single sample) is followed without lag
 * once the window has it: the slope shrinkage removes at most 2 sigma_w of it. */
static void test_slow_turn_with_noise_small_bias(void **state)
{
    (void)state;
    struct angle_tracker t;
    angle_tracker_reset(&t, ANGLE_WRAP_360);
    const double sigma = 0.05;
    double worst = 0.0;
    for (int k = 0; k < 1500; k++) {
        double truth = fmod(100.0 + 0.6 * DT * k, 360.0);
        angle_tracker_update(&t, &TUNE, DT, (float)(truth + sigma * gauss()));
        if (k > 200) {
            worst = fmax(worst, fabs(wrap180(t.out_deg - truth)));
        }
    }
    assert_true(worst < 0.05);
    assert_true(fabs(t.rate_dps - 0.6f) < 0.05f);
}

/* A 90 deg step: the gate restarts the window on the first sample after the step, and the
 * estimate is the new heading from then on (no overshoot, no ringing). */
static void test_step_restarts_without_overshoot(void **state)
{
    (void)state;
    struct angle_tracker t;
    angle_tracker_reset(&t, ANGLE_WRAP_360);
    for (int k = 0; k < 300; k++) {
        angle_tracker_update(&t, &TUNE, DT, (float)(10.0 + 0.01 * gauss()));
    }
    uint32_t restarts = t.restarts;
    for (int k = 0; k < 100; k++) {
        angle_tracker_update(&t, &TUNE, DT, (float)(100.0 + 0.01 * gauss()));
        /* the first sample off the model is held back (it could be an outlier) */
        assert_true(k == 0 ? fabs(t.out_deg - 10.0) < 0.05 : fabs(t.out_deg - 100.0) < 0.05);
    }
    assert_int_equal(t.restarts, restarts + 1u);
}

/* A turn that stops: the rate falls to zero at once, the angle does not run on. */
static void test_turn_stop_no_overshoot(void **state)
{
    (void)state;
    struct angle_tracker t;
    angle_tracker_reset(&t, ANGLE_WRAP_360);
    double h = 0.0;
    for (int k = 0; k < 400; k++) {
        h = 30.0 * DT * k;
        angle_tracker_update(&t, &TUNE, DT, (float)h);
    }
    double worst = 0.0;
    for (int k = 0; k < 100; k++) {
        angle_tracker_update(&t, &TUNE, DT, (float)h);
        if (k == 0) {
            /* held back: one sample further along the turn, never beyond it */
            assert_true(fabs(wrap180(t.out_deg - h) - 30.0 * DT) < 0.01);
        } else {
            worst = fmax(worst, fabs(wrap180(t.out_deg - h)));
        }
    }
    assert_true(worst < 0.01);
    assert_true(fabsf(t.rate_dps) < 0.01f);
}

/* Moves of 30 deg, cosine-eased over 1.5 s (peak 31 deg/s, no sample off the gate), each
 * followed by a 2 s hold, at 0.3 deg of noise per sample (200 nT on a weak horizontal
 * field): the deceleration must not stay in the window. Each hold's mean from 0.5 s after
 * the stop (every 5th sample, the 10 Hz output) must scatter as the mean of the 75 raw
 * samples would, sigma/sqrt(75) = 0.035 deg; the exponential innovation mean this test
 * replaced left 0.10 deg RMS and 0.36 deg at worst. */
static double ease(double u)
{
    return 0.5 * (1.0 - cos(3.141592653589793 * fmin(fmax(u, 0.0), 1.0)));
}

static void test_eased_stop_under_noise_leaves_no_bias(void **state)
{
    (void)state;
    const double sigma = 0.3, step = 30.0, move_s = 1.5, hold_s = 2.0;
    double s2 = 0.0, worst = 0.0;
    int holds = 0;
    for (int run = 0; run < 40; run++) {
        struct angle_tracker t;
        angle_tracker_reset(&t, ANGLE_WRAP_360);
        double h0 = 0.0;
        for (int k = 0; k < 150; k++) {
            angle_tracker_update(&t, &TUNE, DT, (float)(h0 + sigma * gauss()));
        }
        for (int m = 0; m < 12; m++) {
            for (int k = 1; k <= (int)(move_s / DT + 0.5); k++) {
                double h = h0 + step * ease(k * DT / move_s);
                angle_tracker_update(&t, &TUNE, DT, (float)fmod(h + sigma * gauss() + 360.0, 360.0));
            }
            h0 = fmod(h0 + step, 360.0);
            double sum = 0.0;
            int n = 0;
            for (int k = 1; k <= (int)(hold_s / DT + 0.5); k++) {
                angle_tracker_update(&t, &TUNE, DT, (float)fmod(h0 + sigma * gauss() + 360.0, 360.0));
                if (k * DT >= 0.5 - 1e-9 && k % 5 == 0) {
                    sum += wrap180(t.out_deg - h0);
                    n++;
                }
            }
            double e = sum / n;
            s2 += e * e;
            worst = fmax(worst, fabs(e));
            holds++;
        }
    }
    double rms = sqrt(s2 / holds), ideal = sigma / sqrt(75.0);
    print_message("eased stops: hold-mean RMS %.4f (raw mean %.4f), worst %.4f over %d holds\n", rms, ideal, worst,
                  holds);
    assert_true(rms < 1.4 * ideal);   /* 300 seeds: up to 1.23x; the old estimator 2.99x */
    assert_true(worst < 8.0 * ideal); /* 300 seeds: up to 6.7x; the old estimator >= 12.8x */
}

/* E[g(u)^2] for u ~ N(0,1), g(u) = u^3/(u^2+4): the slope the rest output keeps, in slope
 * standard deviations (numerical integration, independent of the code under test). */
static double kept_slope_power(void)
{
    double s = 0.0, h = 1e-3;
    for (double u = -12.0; u < 12.0; u += h) {
        double g = u * u * u / (u * u + 4.0);
        s += g * g * exp(-0.5 * u * u) / sqrt(2.0 * 3.141592653589793) * h;
    }
    return s;
}

/* Rest with white noise sigma: the reported angle after n samples is the window mean
 * (variance sigma^2/n) plus the kept part of the slope times the half window; the LS slope
 * is independent of the mean with variance 12 sigma^2/(n(n^2-1)dt^2), so
 * var = sigma^2/n (1 + 3 c (n-1)/(n+1)), c = E[g^2] (~1.49 sigma^2/n at n = 75, against
 * 3.95 sigma^2/n for the line's end). Measured over many independent runs; the noise
 * estimate converges to sigma^2. */
static void test_rest_variance_matches_least_squares(void **state)
{
    (void)state;
    const double sigma = 0.05;
    const int runs = 400, n = 75; /* 1.5 s at 50 Hz, inside the 2 s window */
    double s_out = 0.0, s_rate = 0.0, s_noise = 0.0;
    unsigned restarts = 0;
    for (int r = 0; r < runs; r++) {
        struct angle_tracker t;
        angle_tracker_reset(&t, ANGLE_WRAP_180);
        for (int k = 0; k < n; k++) {
            angle_tracker_update(&t, &TUNE, DT, (float)(-179.99 + sigma * gauss()));
        }
        double e = wrap180(t.out_deg + 179.99);
        s_out += e * e;
        s_rate += (double)t.rate_dps * t.rate_dps;
        s_noise += t.noise_var;
        restarts += t.restarts;
        assert_true(t.out_deg > -180.0f && t.out_deg <= 180.0f);
    }
    double var_out = s_out / runs, var_rate = s_rate / runs;
    double mean_theory = sigma * sigma / n * (1.0 + 3.0 * kept_slope_power() * (n - 1.0) / (n + 1.0));
    double rate_theory = 12.0 * sigma * sigma / (n * ((double)n * n - 1.0) * DT * DT);
    /* 400 runs: the sample variance is within ~15 % (3 sigma of a chi-square/400). The
 */
    print_message("rest: var %.3g theory %.3g, restarts %u in %d runs\n", var_out, mean_theory, restarts, runs);
    assert_true(var_out > 0.85 * mean_theory && var_out < 1.15 * mean_theory);
    assert_true(var_rate > 0.8 * rate_theory && var_rate < 1.2 * rate_theory);
    assert_true(fabs(s_noise / runs - sigma * sigma) < 0.15 * sigma * sigma);
    /* The variance reduction against one sample at n = 75: ~50x. */
    assert_true(sigma * sigma / var_out > 40.0);
}

/* Long rest: the window stops at memory_s; the noise settles at the fixed-gain level and no
 * false restarts happen (gate and CUSUM together: about one in 100-200 h at 50 Hz,
 * tools/bench_settle.c). */
static void test_long_rest_no_false_restarts(void **state)
{
    (void)state;
    struct angle_tracker t;
    angle_tracker_reset(&t, ANGLE_NO_WRAP);
    double s = 0.0;
    int m = 0;
    for (int k = 0; k < 30000; k++) {
        angle_tracker_update(&t, &TUNE, DT, (float)(5.0 + 0.05 * gauss()));
        if (k > 500) {
            s += (t.out_deg - 5.0) * (t.out_deg - 5.0);
            m++;
        }
    }
    assert_true(t.n == 100.0f); /* 2 s / 20 ms */
    assert_true(t.restarts <= 1u);
    assert_true(sqrt(s / m) < 0.05 / sqrt(100.0) * 1.6);
}

static void test_bad_input_restarts_or_is_ignored(void **state)
{
    (void)state;
    struct angle_tracker t;
    angle_tracker_reset(&t, ANGLE_WRAP_360);
    angle_tracker_update(&t, &TUNE, DT, 10.0f);
    angle_tracker_update(&t, &TUNE, DT, NAN);
    assert_true(t.out_deg == 10.0f);
    angle_tracker_update(&t, &TUNE, -1.0f, 50.0f); /* time going back: restart there */
    assert_true(t.out_deg == 50.0f && t.n == 1.0f);
    angle_tracker_update(&t, &TUNE, INFINITY, 60.0f);
    assert_true(t.out_deg == 60.0f && t.rate_dps == 0.0f);
}

/* The estimator: heading rate with its sign, validity, restarts on gaps. */
static void test_estimator_rate_sign_and_gaps(void **state)
{
    (void)state;
    struct attitude_estimator e;
    attitude_estimator_reset(&e);
    int valid = 1;
    (void)attitude_estimator_heading_rate_dps(&e, &valid);
    assert_false(valid);
    uint64_t t = 5000000u;
    for (int k = 0; k < 100; k++, t += 20000u) {
        attitude_estimator_update(&e, &TUNE, t, (float)fmod(720.0 - 3.0 * 0.02 * k, 360.0), 1, 1.0f, -2.0f);
    }
    float rate = attitude_estimator_heading_rate_dps(&e, &valid);
    assert_true(valid);
    assert_true(fabsf(rate + 3.0f) < 1e-3f); /* bow to port: negative */
    assert_true(fabsf(e.pitch.out_deg - 1.0f) < 1e-4f && fabsf(e.roll.out_deg + 2.0f) < 1e-4f);
    /* heading undefined for longer than the gap limit: the heading channel starts again */
    for (int k = 0; k < 60; k++, t += 20000u) {
        attitude_estimator_update(&e, &TUNE, t, 0.0f, 0, 1.0f, -2.0f);
    }
    assert_false(attitude_estimator_has_heading(&e));
    (void)attitude_estimator_heading_rate_dps(&e, &valid);
    assert_false(valid);
    /* a 2 s gap in the samples restarts the tilt channels */
    t += 2000000u;
    attitude_estimator_update(&e, &TUNE, t, 45.0f, 1, 7.0f, 8.0f);
    assert_true(e.pitch.n == 1.0f && e.pitch.out_deg == 7.0f && e.heading.out_deg == 45.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_rate_turn_no_lag_across_wrap),
        cmocka_unit_test(test_slow_turn_with_noise_small_bias),
        cmocka_unit_test(test_step_restarts_without_overshoot),
        cmocka_unit_test(test_turn_stop_no_overshoot),
        cmocka_unit_test(test_rest_variance_matches_least_squares),
        cmocka_unit_test(test_long_rest_no_false_restarts),
        cmocka_unit_test(test_bad_input_restarts_or_is_ignored),
        cmocka_unit_test(test_eased_stop_under_noise_leaves_no_bias),
        cmocka_unit_test(test_estimator_rate_sign_and_gaps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
