/*
 * The choice between the full ellipsoid (hard + soft iron) and the reduced sphere (hard
 * iron + scale) in cal_space_solve: the sphere when soft iron does not halve the residual
 * or cannot be determined, the ellipsoid when it does. Known distortions, known answers.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "calib/cal_space.h"
#include "space_case.h"
#include "synth.h"

/* n attitudes: headings spread, pitch and roll uniform within ±tilt_deg. */
static void make_case(struct space_case *sc, struct synth_rng *rng, int n, double tilt_deg)
{
    ellipsoid_acc_init(&sc->acc, 0.0f);
    cal_point_buffer_init(&sc->buf);
    sc->n = n;
    for (int i = 0; i < n; i++) {
        double c[3][3], b[3], g[3], m[3];
        synth_euler_to_c(360.0 * i / n + synth_uniform(rng, 0.0, 10.0), synth_uniform(rng, -tilt_deg, tilt_deg),
                         synth_uniform(rng, -tilt_deg, tilt_deg), c);
        synth_body(&sc->d, c, b, g);
        synth_measure(&sc->d, b, sc->d.noise_ut, rng, m);
        vec3f_t mf = vec3f((float)m[0], (float)m[1], (float)m[2]);
        vec3f_t gf = vec3f((float)g[0], (float)g[1], (float)g[2]);
        assert_int_equal(ellipsoid_acc_add(&sc->acc, mf), CAL_OK);
        assert_int_equal(cal_point_buffer_append(&sc->buf, mf, gf), 0);
    }
}

static void set_distortion(struct synth_distortion *d, const double gains[3], const double h[3], double noise)
{
    synth_identity_distortion(d, 48.0, 62.0);
    for (int i = 0; i < 3; i++) {
        d->w[i][i] = d->a[i][i] = 1.0 / gains[i];
        d->s[i][i] = gains[i];
        d->h[i] = h[i];
    }
    d->noise_ut = noise;
}

static void solve(struct space_case *sc, struct cal_result *res)
{
    struct cal_space_options opt;
    cal_space_options_default(&opt);
    assert_int_equal(cal_space_solve(&sc->acc, sc->buf.mag_ut, sc->buf.acc_g, sc->buf.n, &opt, res), CAL_OK);
}

static double hard_iron_error(const struct space_case *sc, const struct cal_result *res)
{
    double e = 0.0;
    const float h[3] = {res->hard_iron_ut.x, res->hard_iron_ut.y, res->hard_iron_ut.z};
    for (int i = 0; i < 3; i++) {
        e += (h[i] - sc->d.h[i]) * (h[i] - sc->d.h[i]);
    }
    return sqrt(e);
}

/* No soft iron at all: the five extra terms can only fit noise, so the sphere is chosen,
 * and it is at least as accurate. */
static void test_pure_hard_iron_picks_sphere(void **state)
{
    (void)state;
    static struct space_case sc;
    struct synth_rng rng;
    synth_seed(&rng, 41);
    const double gains[3] = {1.0, 1.0, 1.0}, h[3] = {12.0, -20.0, 6.0};
    set_distortion(&sc.d, gains, h, 0.05);
    make_case(&sc, &rng, 40, 60.0);
    struct cal_result res;
    solve(&sc, &res);
    assert_int_equal(res.quality.hard_iron_only, 1);
    assert_true(hard_iron_error(&sc, &res) < 0.05);
    struct heading_errors he;
    heading_error_grid_params(&sc.d, &res.params, &he);
    print_message("  sphere: |dh| %.4f uT, heading max level %.3f tilt %.3f deg\n", hard_iron_error(&sc, &res),
                  he.level_max_deg, he.tilt_max_deg);
    assert_true(he.level_max_deg < 0.1 && he.tilt_max_deg < 0.2);
}

/* 4 % soft iron, 12 well-spread attitudes: far above the noise, the ellipsoid is kept (the
 * sphere would leave ~2°). */
static void test_soft_iron_keeps_ellipsoid(void **state)
{
    (void)state;
    static struct space_case sc;
    struct synth_rng rng;
    synth_seed(&rng, 42);
    const double gains[3] = {1.04, 0.96, 1.01}, h[3] = {12.0, -20.0, 6.0};
    set_distortion(&sc.d, gains, h, 0.02);
    space_case_icosa(&sc, &rng, 0.0002, 0);
    struct cal_result res;
    solve(&sc, &res);
    assert_int_equal(res.quality.hard_iron_only, 0);
    struct heading_errors he;
    heading_error_grid_params(&sc.d, &res.params, &he);
    print_message("  ellipsoid: |dh| %.4f uT, heading max level %.3f tilt %.3f deg, rot %d\n",
                  hard_iron_error(&sc, &res), he.level_max_deg, he.tilt_max_deg, res.quality.rotation_observed);
    assert_true(he.level_max_deg < 0.1 && he.tilt_max_deg < 0.2);
}

/* Attitudes only within ±15° of level: too small a cap of the sphere to pin nine terms,
 * enough for the sphere's four: the solve succeeds with the reduced model instead of
 * refusing, and the hard iron is right. */
static void test_small_cap_falls_back_to_sphere(void **state)
{
    (void)state;
    static struct space_case sc;
    struct synth_rng rng;
    synth_seed(&rng, 43);
    const double gains[3] = {1.0, 1.0, 1.0}, h[3] = {-8.0, 3.0, 40.0};
    set_distortion(&sc.d, gains, h, 0.05);
    make_case(&sc, &rng, 60, 15.0);
    struct cal_result res;
    solve(&sc, &res);
    assert_int_equal(res.quality.hard_iron_only, 1);
    print_message("  cap: |dh| %.4f uT\n", hard_iron_error(&sc, &res));
    assert_true(hard_iron_error(&sc, &res) < 0.5);
}

/* The predicted heading error follows the geometry, not just the residual: 12 random
 * points within ±45° of level fit as tightly as 12 well-spread ones but pin the soft iron
 * far less. The solver says so in its prediction, and refuses (POOR_COVERAGE) the sets
 * whose prediction exceeds CAL_MAX_PREDICTED_ERROR_DEG instead of returning a correction
 * that can be degrees off. */
static void test_predicted_error_follows_geometry(void **state)
{
    (void)state;
    static struct space_case sc;
    struct synth_rng rng;
    const double gains[3] = {1.04, 0.96, 1.01}, h[3] = {12.0, -20.0, 6.0};
    const double noise_ut = 0.02;
    double wide_pred = 0.0, wide_act = 0.0, narrow_pred_min = 1e9;
    int refused = 0, accepted = 0;
    for (int k = 0; k < 2; k++) {
        for (int trial = 0; trial < 20; trial++) {
            synth_seed(&rng, 100u + (unsigned)trial);
            set_distortion(&sc.d, gains, h, noise_ut);
            if (k == 0) {
                space_case_icosa(&sc, &rng, 0.0002, 0);
            } else {
                make_case(&sc, &rng, 12, 45.0);
            }
            struct cal_result res;
            struct cal_space_options opt;
            cal_space_options_default(&opt);
            opt.recover_rotation = 0;
            opt.point_noise_ut = (float)noise_ut;
            enum cal_reason why = cal_space_solve(&sc.acc, sc.buf.mag_ut, sc.buf.acc_g, sc.buf.n, &opt, &res);
            struct heading_errors he = {0};
            if (why == CAL_OK) {
                heading_error_grid_params(&sc.d, &res.params, &he);
            }
            if (getenv("PREDICT_TRACE")) {
                print_message("    %s trial %d: %s predicted %.3f actual rms %.3f max %.3f\n", k ? "narrow" : "wide",
                              trial, cal_reason_name(why), res.quality.heading_error_deg, he.tilt_rms_deg,
                              he.tilt_max_deg);
            }
            if (k == 0) {
                assert_int_equal(why, CAL_OK);
                wide_pred += res.quality.heading_error_deg * res.quality.heading_error_deg;
                wide_act += he.tilt_rms_deg * he.tilt_rms_deg;
                continue;
            }
            if (why == CAL_FAIL_POOR_COVERAGE) {
                refused++;
                continue;
            }
            assert_int_equal(why, CAL_OK);
            accepted++;
            narrow_pred_min = fmin(narrow_pred_min, res.quality.heading_error_deg);
            /* Accepted: the prediction is within the limit and the truth within reach of it. */
            assert_true(res.quality.heading_error_deg <= CAL_MAX_PREDICTED_ERROR_DEG);
            assert_true(he.tilt_rms_deg < 3.0 * CAL_MAX_PREDICTED_ERROR_DEG);
        }
    }
    wide_pred = sqrt(wide_pred / 20.0);
    wide_act = sqrt(wide_act / 20.0);
    print_message("  wide: predicted %.4f / actual %.4f deg RMS; narrow: %d accepted (predicted >= %.3f), %d refused\n",
                  wide_pred, wide_act, accepted, narrow_pred_min, refused);
    assert_true(wide_pred > 0.5 * wide_act && wide_pred < 2.0 * wide_act);
    assert_true(refused >= 1 && accepted >= 1);
    assert_true(narrow_pred_min > 2.0 * wide_pred);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pure_hard_iron_picks_sphere),
        cmocka_unit_test(test_soft_iron_keeps_ellipsoid),
        cmocka_unit_test(test_small_cap_falls_back_to_sphere),
        cmocka_unit_test(test_predicted_error_follows_geometry),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
