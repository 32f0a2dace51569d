/*
 * angle_tracker.h — one angle (heading, pitch or roll) tracked with its rate: quiet at rest,
 * no lag in a constant-rate turn, and no overshoot after a turn stops.
 *
 * Model: constant rate (angle a, rate w). Between restarts the state is the exact recursive
 * least-squares straight-line fit to the samples of the current window (the growing-memory
 * alpha-beta gains alpha_n = 2(2n-1)/(n(n+1)), beta_n = 6/(n(n+1))); the window grows up to
 * n_max = memory_s / dt samples and then fades with the gains of n_max. The window restarts
 * from the last two samples (n = 2) when the measurement leaves the model: two innovations
 * in a row beyond gate_sigma standard deviations on the same side (a single one is held
 * back as an outlier), or either of two one-sided CUSUMs of the normalised innovations
 * (drift 0.5) beyond 2.8 gate_sigma: a change of rate too gradual for any single sample, such as the
 * eased stop of a move under noise, which would otherwise stay in the window and bias the
 * rest that follows. The noise the gate is measured in is estimated on line from the
 * second differences of the measurements (variance 6 sigma^2 for white noise, zero for any
 * constant-rate turn), so no sensor noise has to be configured.
 *
 * The reported angle is the fit's line at the latest sample with its slope w shrunk towards
 * zero, w * w^2 / (w^2 + (2 sigma_w)^2): at rest (slope not significant) it is the window's
 * plain mean (variance sigma^2/n instead of 4 sigma^2/n); in a turn (w >> sigma_w) it is the
 * line's end (no lag; the bias, at most sigma_w (n-1) dt / 2 near w = 2 sigma_w, vanishes as
 * w grows).
 *
 * Angles in degrees; every difference is wrapped to (-180, 180], so 359.9 -> 0.1 is a change
 * of +0.2. Pure: time is passed in (dt_s), no static state, O(1) per sample.
 */
#ifndef CALIB_ANGLE_TRACKER_H
#define CALIB_ANGLE_TRACKER_H

#include <stdint.h>

enum angle_wrap {
    ANGLE_WRAP_360, /* heading: reported in [0, 360) */
    ANGLE_WRAP_180, /* roll: reported in (-180, 180] */
    ANGLE_NO_WRAP,  /* pitch: reported as is */
};

struct angle_tracker_tuning {
    float memory_s;   /* longest window at rest, seconds (> 0) */
    float gate_sigma; /* restart threshold for one innovation, in its standard deviations */
};

struct angle_tracker {
    float angle_deg;     /* line value at the latest sample (wrapped per wrap) */
    float out_deg;       /* reported estimate at the latest sample (wrapped per wrap) */
    float rate_dps;      /* line slope, deg/s */
    float n;             /* samples in the window (1 after a restart), <= n_max */
    float noise_var;     /* per-sample measurement variance estimate, deg^2 (0: none yet) */
    float noise_count;   /* second differences averaged so far (saturates) */
    float cusum_up;      /* one-sided CUSUMs of the normalised innovations, */
    float cusum_down;    /* positive and negative (Page's test) */
    float last_z_deg;    /* previous measurement */
    float last_d1_deg;   /* previous first difference of the measurements */
    float last_dt_s;     /* spacing of that difference */
    uint32_t samples;    /* measurements since reset (saturates) */
    uint32_t restarts;   /* windows restarted by the gate (saturates) */
    int8_t pending;      /* sign of a held-back innovation beyond the gate, 0: none */
    enum angle_wrap wrap;
};

void angle_tracker_reset(struct angle_tracker *t, enum angle_wrap wrap);
/* One measurement z_deg taken dt_s after the previous one (dt_s > 0 and finite; otherwise
 * the tracker restarts at z_deg). */
void angle_tracker_update(struct angle_tracker *t, const struct angle_tracker_tuning *tune, float dt_s, float z_deg);
/* Standard deviation of the slope of the current window, deg/s, for sample spacing dt_s
 * (1e9 for n < 2: no slope yet). */
float angle_tracker_rate_sigma(const struct angle_tracker *t, float dt_s);

#endif /* CALIB_ANGLE_TRACKER_H */
