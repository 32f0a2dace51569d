#include "calib/angle_tracker.h"

#include <math.h>

#include "calib/angles.h"

/* The gate never measures in less than this (deg): log quantisation and float rounding on
 * noise-free data must not restart the window on every sample. */
#define NOISE_FLOOR_DEG 0.002f
/* Time constant of the noise-variance estimate once it has warmed up (s). */
#define NOISE_TAU_S 2.0f
/* Page's CUSUM of the normalised innovations r: S+ = max(0, S+ + r - k), S- likewise for -r;
 * a restart (from the last two samples, as the gate's) when either passes
 * h = CUSUM_GATE_PER_SIGMA * gate. k = 0.5 is tuned to a persistent shift of one innovation
 * standard deviation. At the default gate (h = 14) the eased stop of a move at 0.3 deg of
 * noise is seen within a few tenths of a second (the earlier exponential mean of r, weight
 * 0.2, missed it and left up to 0.36 deg in a 2 s hold), and a false restart at rest is
 * rare: 1 in 200 h of continuous rest, 7 in 111 h of 20 s runs from a reset
 * (tools/bench_settle.c; h = 12: 11 in 100 h). Not before 2 s of noise estimate: a young
 * one misjudges r. Restarting instead from the line since the CUSUM was last zero was
 * tried: it softens the rate spike of a false restart at rest, but near a stop that line
 * holds the end of the move and biases the hold (0.31 deg at pitch 60 deg, 5 mg). */
#define CUSUM_DRIFT 0.5f
#define CUSUM_GATE_PER_SIGMA 2.8f
#define CUSUM_MIN_NOISE_COUNT 100.0f
/* No gate at all before this many second differences (a noise estimate from fewer is too rough). */
#define GATE_MIN_NOISE_COUNT 10.0f
/* Slope shrinkage of the reported angle, in slope standard deviations. */
#define SHRINK_SIGMAS 2.0f

static float wrap_out(enum angle_wrap w, float deg)
{
    switch (w) {
    case ANGLE_WRAP_360: return angle_wrap_360(deg);
    case ANGLE_WRAP_180: return angle_wrap_180(deg);
    default: return deg;
    }
}

void angle_tracker_reset(struct angle_tracker *t, enum angle_wrap wrap)
{
    *t = (struct angle_tracker){0};
    t->wrap = wrap;
}

/* Variance of an n-point least-squares slope, in units of sigma^2 / dt^2. */
static float slope_var_factor(float n)
{
    return n < 1.5f ? 1e18f : 12.0f / (n * (n * n - 1.0f));
}

float angle_tracker_rate_sigma(const struct angle_tracker *t, float dt_s)
{
    if (t->n < 1.5f || !(dt_s > 0.0f)) {
        return 1e9f;
    }
    float var = fmaxf(t->noise_var, NOISE_FLOOR_DEG * NOISE_FLOOR_DEG) * slope_var_factor(t->n);
    return sqrtf(var) / dt_s;
}

static void restart(struct angle_tracker *t, float z_deg)
{
    t->angle_deg = wrap_out(t->wrap, z_deg);
    t->out_deg = t->angle_deg;
    t->rate_dps = 0.0f;
    t->n = 1.0f;
    t->cusum_up = 0.0f;
    t->cusum_down = 0.0f;
    t->pending = 0;
}

/* A new window from the last two measurements (d1 apart, dt_s between them). */
static void restart_line(struct angle_tracker *t, float z_deg, float d1, float dt_s)
{
    restart(t, z_deg);
    t->rate_dps = d1 / dt_s;
    t->n = 2.0f;
    if (t->restarts < UINT32_MAX) {
        t->restarts++;
    }
}

/* Second differences of the measurements (scaled to the current spacing): their mean
 * square / 6 is the white-noise variance and is blind to any constant rate. Outliers
 * (the one sample where a turn starts or stops) are limited to 16 times the estimate. */
static void update_noise(struct angle_tracker *t, float dt_s, float d1)
{
    if (t->samples < 2 || !(t->last_dt_s > 0.0f)) {
        return;
    }
    float d2 = d1 - t->last_d1_deg * (dt_s / t->last_dt_s);
    float v = d2 * d2 * (1.0f / 6.0f);
    if (t->noise_count > 0.0f) {
        v = fminf(v, 16.0f * fmaxf(t->noise_var, NOISE_FLOOR_DEG * NOISE_FLOOR_DEG));
    }
    /* Plain average while warming up, then an exponential one of NOISE_TAU_S. */
    float k = fmaxf(1.0f / (t->noise_count + 1.0f), dt_s / NOISE_TAU_S);
    t->noise_var += k * (v - t->noise_var);
    if (t->noise_count < 1e6f) {
        t->noise_count += 1.0f;
    }
}

void angle_tracker_update(struct angle_tracker *t, const struct angle_tracker_tuning *tune, float dt_s, float z_deg)
{
    if (!isfinite(z_deg)) {
        return;
    }
    if (t->samples == 0 || !(dt_s > 0.0f) || !isfinite(dt_s)) {
        restart(t, z_deg);
        t->samples = 1;
        t->last_z_deg = z_deg;
        t->last_dt_s = 0.0f;
        return;
    }
    const float d1 = angle_wrap_180(z_deg - t->last_z_deg);
    update_noise(t, dt_s, d1);
    t->last_d1_deg = d1;
    t->last_dt_s = dt_s;
    t->last_z_deg = z_deg;
    if (t->samples < UINT32_MAX) {
        t->samples++;
    }

    const float pred_deg = t->angle_deg + t->rate_dps * dt_s;
    const float e = angle_wrap_180(z_deg - pred_deg);
    const float var = fmaxf(t->noise_var, NOISE_FLOOR_DEG * NOISE_FLOOR_DEG);
    /* Innovation variance: the measurement plus the n-point line's one-step prediction
     * (2(2n+1)/(n(n-1)) sigma^2). */
    const float n = t->n;
    const float pred_factor = n < 1.5f ? 0.0f : 2.0f * (2.0f * n + 1.0f) / (n * (n - 1.0f));
    const float r = e / sqrtf(var * (1.0f + pred_factor));
    if (n >= 1.5f && t->noise_count >= GATE_MIN_NOISE_COUNT) {
        if (fabsf(r) > tune->gate_sigma) {
            if ((float)t->pending * r > 0.0f) {
                restart_line(t, z_deg, d1, dt_s); /* two in a row: the motion changed */
                return;
            }
            /* One sample off the model: held back (an outlier moves nothing); the state
             * advances to this sample's time. */
            t->pending = r > 0.0f ? 1 : -1;
            t->angle_deg = wrap_out(t->wrap, pred_deg);
            t->out_deg = wrap_out(t->wrap, t->out_deg + t->rate_dps * dt_s);
            return;
        }
        t->pending = 0;
        /* (only once the noise estimate has settled: a young one inflates r) */
        if (t->noise_count >= CUSUM_MIN_NOISE_COUNT) {
            t->cusum_up = fmaxf(0.0f, t->cusum_up + r - CUSUM_DRIFT);
            t->cusum_down = fmaxf(0.0f, t->cusum_down - r - CUSUM_DRIFT);
            if (fmaxf(t->cusum_up, t->cusum_down) > CUSUM_GATE_PER_SIGMA * tune->gate_sigma) {
                restart_line(t, z_deg, d1, dt_s); /* a gradual change of rate */
                return;
            }
        }
    }

    const float n_max = fmaxf(2.0f, tune->memory_s / dt_s);
    const float m = fminf(n + 1.0f, n_max);
    t->n = m;
    const float alpha = 2.0f * (2.0f * m - 1.0f) / (m * (m + 1.0f));
    const float beta = 6.0f / (m * (m + 1.0f));
    t->angle_deg = wrap_out(t->wrap, pred_deg + alpha * e);
    t->rate_dps += beta * e / dt_s;

    /* Reported: the line at the latest sample with its slope shrunk by SHRINK_SIGMAS of its
     * standard deviation; at a zero slope that is the window's centre value (its mean). */
    const float sw = angle_tracker_rate_sigma(t, dt_s);
    const float w = t->rate_dps;
    const float ks = SHRINK_SIGMAS * sw;
    const float w_kept = w * (w * w / (w * w + ks * ks + 1e-30f));
    const float half_window_s = 0.5f * (m - 1.0f) * dt_s;
    t->out_deg = wrap_out(t->wrap, t->angle_deg - (w - w_kept) * half_window_s);
}
