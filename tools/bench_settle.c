/*
 * bench_settle.c - how the attitude estimator's output settles after a move, against the
 * white-noise limit, and how often it restarts at rest (docs/estimator.md):
 *   ./bench_settle [runs]   (runs also sets the hours of the two continuous rests)
 * Moves are cosine-eased (as scenario-gen's), each followed by a 2 s hold; a hold's figure
 * is the mean of every 5th sample (the 10 Hz output) from 0.5 s after the stop, as
 * tools/heading_report.py judges it. The limit is the mean of those 75 raw samples,
 * sigma/sqrt(75).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "calib/angle_tracker.h"

#define DT_S 0.02
#define HOLD_S 2.0
#define SETTLE_S 0.5

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;

static double uniform(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return ((double)(rng_state >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(void)
{
    return sqrt(-2.0 * log(uniform())) * cos(6.283185307179586 * uniform());
}

static double ease(double u)
{
    return 0.5 * (1.0 - cos(3.141592653589793 * fmin(fmax(u, 0.0), 1.0)));
}

struct settle_result {
    double hold_rms_deg, hold_worst_deg;
    double restarts_per_move;
};

/* runs x 12 moves of step_deg over move_s, noise sigma_deg per sample. */
static struct settle_result settle(double sigma_deg, double step_deg, double move_s, int runs)
{
    const struct angle_tracker_tuning tune = {2.0f, 5.0f};
    double s2 = 0.0, worst = 0.0, restarts = 0.0;
    int holds = 0;
    for (int run = 0; run < runs; run++) {
        struct angle_tracker t;
        angle_tracker_reset(&t, ANGLE_NO_WRAP);
        double h0 = 0.0;
        for (int k = 0; k < 150; k++) {
            angle_tracker_update(&t, &tune, (float)DT_S, (float)(h0 + sigma_deg * gauss()));
        }
        const uint32_t r0 = t.restarts;
        for (int m = 0; m < 12; m++) {
            for (int k = 1; k <= (int)(move_s / DT_S + 0.5); k++) {
                const double h = h0 + step_deg * ease(k * DT_S / move_s);
                angle_tracker_update(&t, &tune, (float)DT_S, (float)(h + sigma_deg * gauss()));
            }
            h0 += step_deg;
            double sum = 0.0;
            int n = 0;
            for (int k = 1; k <= (int)(HOLD_S / DT_S + 0.5); k++) {
                angle_tracker_update(&t, &tune, (float)DT_S, (float)(h0 + sigma_deg * gauss()));
                if (k * DT_S >= SETTLE_S - 1e-9 && k % 5 == 0) {
                    sum += t.out_deg - h0;
                    n++;
                }
            }
            const double e = sum / n;
            s2 += e * e;
            worst = fmax(worst, fabs(e));
            holds++;
        }
        restarts += (double)(t.restarts - r0);
    }
    return (struct settle_result){sqrt(s2 / holds), worst, restarts / holds};
}

/* Restarts in runs x samples at rest, each run from a reset (a young noise estimate) and
 * over the long run. */
static double rest_restarts(int runs, int samples)
{
    const struct angle_tracker_tuning tune = {2.0f, 5.0f};
    double restarts = 0.0;
    for (int run = 0; run < runs; run++) {
        struct angle_tracker t;
        angle_tracker_reset(&t, ANGLE_NO_WRAP);
        for (int k = 0; k < samples; k++) {
            angle_tracker_update(&t, &tune, (float)DT_S, (float)(0.05 * gauss()));
        }
        restarts += t.restarts;
    }
    return restarts;
}

/* One continuous rest of the given hours at sigma_deg, judged after its first minute: the
 * restarts, and the worst output error and rate (while the rate counts as valid, n >= 5)
 * they cause. */
static void rest_steady(double sigma_deg, double hours)
{
    const struct angle_tracker_tuning tune = {2.0f, 5.0f};
    struct angle_tracker t;
    angle_tracker_reset(&t, ANGLE_NO_WRAP);
    const long samples = (long)(hours * 3600.0 / DT_S), warm = (long)(60.0 / DT_S);
    uint32_t r0 = 0;
    double worst_deg = 0.0, worst_rate_dpm = 0.0;
    for (long k = 0; k < samples; k++) {
        angle_tracker_update(&t, &tune, (float)DT_S, (float)(sigma_deg * gauss()));
        if (k == warm) {
            r0 = t.restarts;
        } else if (k > warm) {
            worst_deg = fmax(worst_deg, fabs(t.out_deg));
            if (t.n >= 5.0f) {
                worst_rate_dpm = fmax(worst_rate_dpm, fabs(60.0 * t.rate_dps));
            }
        }
    }
    printf("rest %.0f h at sigma %.2f deg: %u restarts after the first minute; worst output %.3f deg, worst rate "
           "%.1f deg/min\n",
           hours, sigma_deg, t.restarts - r0, worst_deg, worst_rate_dpm);
}

int main(int argc, char **argv)
{
    const int runs = argc > 1 ? atoi(argv[1]) : 100;
    if (runs < 1) {
        fprintf(stderr, "usage: bench_settle [runs >= 1]\n");
        return 2;
    }
    static const double sigmas[] = {0.02, 0.1, 0.3};
    static const double moves[][2] = {{5.0, 1.0}, {30.0, 1.5}, {90.0, 3.0}};
    printf("%-9s %-12s %-14s %-14s %-12s %s\n", "sigma deg", "move", "hold RMS deg", "limit deg", "worst deg",
           "restarts/move");
    for (size_t i = 0; i < sizeof sigmas / sizeof sigmas[0]; i++) {
        for (size_t j = 0; j < sizeof moves / sizeof moves[0]; j++) {
            const struct settle_result r = settle(sigmas[i], moves[j][0], moves[j][1], runs);
            printf("%-9.2f %3.0f in %.1f s  %-14.4f %-14.4f %-12.4f %.1f\n", sigmas[i], moves[j][0], moves[j][1],
                   r.hold_rms_deg, sigmas[i] / sqrt(75.0), r.hold_worst_deg, r.restarts_per_move);
        }
    }
    const int rest_runs = 200 * runs, rest_samples = 1000;
    const double false_restarts = rest_restarts(rest_runs, rest_samples);
    const double hours = rest_runs * (double)rest_samples * DT_S / 3600.0;
    printf("at rest: %.0f restarts in %.1f h at 50 Hz (%d runs of %d samples from a reset): one per %.1f h\n",
           false_restarts, hours, rest_runs, rest_samples, false_restarts > 0 ? hours / false_restarts : INFINITY);
    rest_steady(0.05, runs);
    rest_steady(0.3, runs);
    return 0;
}
