#include "space_case.h"

#include <math.h>
#include <string.h>

void space_case_icosa(struct space_case *sc, struct synth_rng *rng, double acc_noise_g,
                      int give_field)
{
    ellipsoid_acc_init(&sc->acc, give_field ? (float)sc->d.field_ut : 0.0f);
    cal_point_buffer_init(&sc->buf);
    double twist0 = synth_uniform(rng, 0.0, 360.0);
    sc->n = 12;
    for (int i = 0; i < 12; i++) {
        double c[3][3], b[3], g[3];
        synth_icosa_attitude(&sc->d, i, twist0, c);
        synth_body(&sc->d, c, b, g);
        synth_measure(&sc->d, b, sc->d.noise_ut, rng, sc->m[i]);
        for (int k = 0; k < 3; k++) {
            sc->g[i][k] = g[k] + acc_noise_g * synth_gauss(rng);
        }
        vec3f_t mf = vec3f((float)sc->m[i][0], (float)sc->m[i][1], (float)sc->m[i][2]);
        vec3f_t gf = vec3f((float)sc->g[i][0], (float)sc->g[i][1], (float)sc->g[i][2]);
        ellipsoid_acc_add(&sc->acc, mf);
        cal_point_buffer_append(&sc->buf, mf, gf);
    }
}

void heading_error_grid(const struct synth_distortion *d, const double a[3][3],
                        const double c[3], struct heading_errors *out)
{
    out->level_max_deg = 0.0;
    out->tilt_max_deg = 0.0;
    double s_level = 0.0, s_tilt = 0.0;
    int n_level = 0, n_tilt = 0;
    for (int hi = 0; hi < 24; hi++) {
        for (int pi = -2; pi <= 2; pi++) {
            for (int ri = -2; ri <= 2; ri++) {
                double cm[3][3], b[3], g[3], m1[3], m2[3];
                synth_euler_to_c(15.0 * hi, 30.0 * pi, 30.0 * ri, cm);
                synth_body(d, cm, b, g);
                synth_measure(d, b, 0.0, NULL, m1);
                for (int i = 0; i < 3; i++) {
                    m2[i] = a[i][0] * m1[0] + a[i][1] * m1[1] + a[i][2] * m1[2] + c[i];
                }
                double e = fabs(synth_angle_diff_deg(synth_heading_deg(g, m2), synth_heading_deg(g, b)));
                if (pi == 0 && ri == 0) {
                    out->level_max_deg = fmax(out->level_max_deg, e);
                    s_level += e * e;
                    n_level++;
                }
                s_tilt += e * e;
                n_tilt++;
                if (e > out->tilt_max_deg) {
                    out->tilt_max_deg = e;
                }
            }
        }
    }
    out->level_rms_deg = sqrt(s_level / n_level);
    out->tilt_rms_deg = sqrt(s_tilt / n_tilt);
}

void heading_error_grid_params(const struct synth_distortion *d, const struct onsite_params *p,
                               struct heading_errors *out)
{
    double a[3][3], c[3] = {p->c.x, p->c.y, p->c.z};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a[i][j] = p->a.m[i][j];
        }
    }
    heading_error_grid(d, a, c, out);
}
