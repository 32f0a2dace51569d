#include "synth.h"

#include <math.h>
#include <stddef.h>

#define SYNTH_PI 3.14159265358979323846
#define D2R (SYNTH_PI / 180.0)

void synth_seed(struct synth_rng *rng, unsigned long long seed)
{
    rng->state = seed * 0x9E3779B97F4A7C15ull + 0x1234567ull;
    if (rng->state == 0) {
        rng->state = 1;
    }
}

static unsigned long long next_u64(struct synth_rng *rng)
{
    unsigned long long x = rng->state;   /* xorshift64* */
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    rng->state = x;
    return x * 2685821657736338717ull;
}

double synth_uniform(struct synth_rng *rng, double lo, double hi)
{
    double u = (double)(next_u64(rng) >> 11) * (1.0 / 9007199254740992.0);
    return lo + (hi - lo) * u;
}

double synth_gauss(struct synth_rng *rng)
{
    double u1 = synth_uniform(rng, 1e-300, 1.0);
    double u2 = synth_uniform(rng, 0.0, 1.0);
    return sqrt(-2.0 * log(u1)) * cos(2.0 * SYNTH_PI * u2);
}

void synth_default_ranges(struct synth_ranges *r)
{
    r->hard_max_frac = 1.2;
    r->gain_min = 0.7;
    r->gain_max = 1.3;
    r->offdiag_max = 0.15;
    r->rot_max_deg = 3.0;
    r->noise_max_ut = 0.2;
    r->field_min_ut = 22.0;
    r->field_max_ut = 65.0;
    r->dip_max_deg = 80.0;
}

static void mat_mul(const double (*a)[3], const double (*b)[3], double (*out)[3])
{
    double t[3][3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            t[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out[i][j] = t[i][j];
        }
    }
}

static void mat_inv(const double (*m)[3], double (*out)[3])
{
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    double k = 1.0 / det;
    out[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) * k;
    out[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * k;
    out[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * k;
    out[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) * k;
    out[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * k;
    out[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * k;
    out[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) * k;
    out[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * k;
    out[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * k;
}

static void axis_angle(const double axis[3], double angle_rad, double r[3][3])
{
    double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    double k[3] = {axis[0] / n, axis[1] / n, axis[2] / n};
    double c = cos(angle_rad), s = sin(angle_rad), v = 1.0 - c;
    r[0][0] = c + k[0] * k[0] * v;
    r[0][1] = k[0] * k[1] * v - k[2] * s;
    r[0][2] = k[0] * k[2] * v + k[1] * s;
    r[1][0] = k[1] * k[0] * v + k[2] * s;
    r[1][1] = c + k[1] * k[1] * v;
    r[1][2] = k[1] * k[2] * v - k[0] * s;
    r[2][0] = k[2] * k[0] * v - k[1] * s;
    r[2][1] = k[2] * k[1] * v + k[0] * s;
    r[2][2] = c + k[2] * k[2] * v;
}

static void finish(struct synth_distortion *d)
{
    mat_mul((const double (*)[3])d->r, (const double (*)[3])d->w, d->a);
    mat_inv((const double (*)[3])d->a, d->s);
}

void synth_identity_distortion(struct synth_distortion *d, double field_ut, double dip_deg)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            d->w[i][j] = (i == j) ? 1.0 : 0.0;
            d->r[i][j] = (i == j) ? 1.0 : 0.0;
        }
        d->h[i] = 0.0;
    }
    d->field_ut = field_ut;
    d->dip_deg = dip_deg;
    d->noise_ut = 0.0;
    finish(d);
}

void synth_random_distortion(struct synth_rng *rng, const struct synth_ranges *rg,
                             struct synth_distortion *d)
{
    d->field_ut = synth_uniform(rng, rg->field_min_ut, rg->field_max_ut);
    d->dip_deg = synth_uniform(rng, -rg->dip_max_deg, rg->dip_max_deg);
    d->noise_ut = synth_uniform(rng, 0.0, rg->noise_max_ut);
    for (int i = 0; i < 3; i++) {
        d->w[i][i] = synth_uniform(rng, rg->gain_min, rg->gain_max);
    }
    d->w[0][1] = d->w[1][0] = synth_uniform(rng, -rg->offdiag_max, rg->offdiag_max);
    d->w[0][2] = d->w[2][0] = synth_uniform(rng, -rg->offdiag_max, rg->offdiag_max);
    d->w[1][2] = d->w[2][1] = synth_uniform(rng, -rg->offdiag_max, rg->offdiag_max);
    double axis[3] = {synth_gauss(rng), synth_gauss(rng), synth_gauss(rng)};
    axis_angle(axis, synth_uniform(rng, 0.0, rg->rot_max_deg) * D2R, d->r);
    double hd[3] = {synth_gauss(rng), synth_gauss(rng), synth_gauss(rng)};
    double hn = sqrt(hd[0] * hd[0] + hd[1] * hd[1] + hd[2] * hd[2]);
    double hm = synth_uniform(rng, 0.0, rg->hard_max_frac) * d->field_ut;
    for (int i = 0; i < 3; i++) {
        d->h[i] = hd[i] / hn * hm;
    }
    finish(d);
}

void synth_euler_to_c(double heading_deg, double pitch_deg, double roll_deg, double c[3][3])
{
    double ps = heading_deg * D2R, th = pitch_deg * D2R, ph = roll_deg * D2R;
    double rz[3][3] = {{cos(ps), -sin(ps), 0}, {sin(ps), cos(ps), 0}, {0, 0, 1}};
    double ry[3][3] = {{cos(th), 0, sin(th)}, {0, 1, 0}, {-sin(th), 0, cos(th)}};
    double rx[3][3] = {{1, 0, 0}, {0, cos(ph), -sin(ph)}, {0, sin(ph), cos(ph)}};
    double t[3][3];
    mat_mul(rz, ry, t);
    mat_mul(t, rx, c);
}

void synth_icosa_attitude(const struct synth_distortion *d, int i, double twist0_deg,
                          double c[3][3])
{
    const double p = (1.0 + sqrt(5.0)) / 2.0;
    const double v[12][3] = {
        {0, 1, p}, {0, -1, p}, {0, 1, -p}, {0, -1, -p}, {1, p, 0}, {-1, p, 0},
        {1, -p, 0}, {-1, -p, 0}, {p, 0, 1}, {-p, 0, 1}, {p, 0, -1}, {-p, 0, -1},
    };
    double n = sqrt(1.0 + p * p);
    double u[3] = {v[i][0] / n, v[i][1] / n, v[i][2] / n};
    double dip = d->dip_deg * D2R;
    double f[3] = {cos(dip), 0.0, sin(dip)};
    /* C maps body u onto NED f: rotation about u×f by the angle between them. */
    double ax[3] = {u[1] * f[2] - u[2] * f[1], u[2] * f[0] - u[0] * f[2], u[0] * f[1] - u[1] * f[0]};
    double sn = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
    double cs = u[0] * f[0] + u[1] * f[1] + u[2] * f[2];
    double align[3][3];
    if (sn < 1e-9) {
        double perp[3] = {-f[2], 0.0, f[0]};
        axis_angle(perp, cs > 0 ? 0.0 : SYNTH_PI, align);
    } else {
        axis_angle(ax, atan2(sn, cs), align);
    }
    double twist[3][3];
    axis_angle(f, (twist0_deg + 137.5 * i) * D2R, twist);
    mat_mul(twist, align, c);
}

void synth_body(const struct synth_distortion *d, const double c[3][3], double b[3], double g[3])
{
    double dip = d->dip_deg * D2R;
    double bn[3] = {d->field_ut * cos(dip), 0.0, d->field_ut * sin(dip)};
    for (int i = 0; i < 3; i++) {   /* Cᵀ·v */
        b[i] = c[0][i] * bn[0] + c[1][i] * bn[1] + c[2][i] * bn[2];
        g[i] = c[2][i];
    }
}

void synth_measure(const struct synth_distortion *d, const double b[3], double noise_ut,
                   struct synth_rng *rng, double m1[3])
{
    for (int i = 0; i < 3; i++) {
        m1[i] = d->s[i][0] * b[0] + d->s[i][1] * b[1] + d->s[i][2] * b[2] + d->h[i];
        if (noise_ut > 0.0 && rng != NULL) {
            m1[i] += noise_ut * synth_gauss(rng);
        }
    }
}

double synth_heading_deg(const double g[3], const double m[3])
{
    double beta = atan2(-g[0], sqrt(g[1] * g[1] + g[2] * g[2]));
    double gamma = atan2(g[1], g[2]);
    double cb = cos(beta), sb = sin(beta), cg = cos(gamma), sg = sin(gamma);
    double my1 = cg * m[1] - sg * m[2];
    double mz1 = sg * m[1] + cg * m[2];
    double mx2 = cb * m[0] + sb * mz1;
    double h = -atan2(my1, mx2) / D2R;
    return (h < 0.0) ? h + 360.0 : h;
}

double synth_angle_diff_deg(double a, double b)
{
    double d = fmod(a - b, 360.0);
    if (d > 180.0) {
        d -= 360.0;
    } else if (d <= -180.0) {
        d += 360.0;
    }
    return d;
}
