/* Seed eqs. 4/5 (calib/factory_correction.c): raw readings built by inverting the model
 * in double precision here, then corrected by the code under test. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>

#include "calib/factory_correction.h"
#include "ref_math.h"

static uint32_t lcg_state = 12345u;
/* Uniform in [-1, 1). */
static double urand(void)
{
    lcg_state = lcg_state * 1664525u + 1013904223u;
    return (double)(lcg_state >> 8) / (double)(1u << 23) - 1.0;
}

/* T of eq. 4/5, written from the paper. */
static rmat ref_t(const double th[3])
{
    double ca = cos(th[0]), sa = sin(th[0]), cb = cos(th[1]), sb = sin(th[1]), cc = cos(th[2]), sc = sin(th[2]);
    rmat t = {{{ca * cc, 0, 0}, {ca * sc, cb, 0}, {sa, sb, 1}}};
    return t;
}

/* v0 = (T⁻¹ v1 − o) / k; T lower-triangular: forward substitution. */
static rvec ref_raw(const double k[3], const double o[3], const double th[3], rvec v1)
{
    rmat t = ref_t(th);
    double y0 = v1.v[0] / t.m[0][0];
    double y1 = (v1.v[1] - t.m[1][0] * y0) / t.m[1][1];
    double y2 = (v1.v[2] - t.m[2][0] * y0 - t.m[2][1] * y1) / t.m[2][2];
    return rvec3((y0 - o[0]) / k[0], (y1 - o[1]) / k[1], (y2 - o[2]) / k[2]);
}

struct ref_axis {
    double k[3], o[3], th[3];
};

static struct ref_axis random_axis(double max_offset)
{
    struct ref_axis a;
    for (int i = 0; i < 3; i++) {
        a.k[i] = 1.0 + 0.05 * urand();
        a.o[i] = max_offset * urand();
        a.th[i] = 1.0 * REF_D2R * urand();
    }
    return a;
}

static struct factory_axis_params to_params(const struct ref_axis *a)
{
    struct factory_axis_params p;
    p.gain = vec3f((float)a->k[0], (float)a->k[1], (float)a->k[2]);
    p.offset = vec3f((float)a->o[0], (float)a->o[1], (float)a->o[2]);
    p.nonorth_rad = vec3f((float)a->th[0], (float)a->th[1], (float)a->th[2]);
    return p;
}

static double rel_err(vec3f_t got, rvec want)
{
    double dx = got.x - want.v[0], dy = got.y - want.v[1], dz = got.z - want.v[2];
    double n = sqrt(want.v[0] * want.v[0] + want.v[1] * want.v[1] + want.v[2] * want.v[2]);
    return sqrt(dx * dx + dy * dy + dz * dz) / n;
}

static vec3f_t to_f(rvec v) { return vec3f((float)v.v[0], (float)v.v[1], (float)v.v[2]); }

static void test_nonorth_matrix(void **state)
{
    (void)state;
    const double th[3] = {0.01, -0.015, 0.0174};
    rmat t = ref_t(th);
    mat3f_t m = factory_nonorth_matrix(vec3f((float)th[0], (float)th[1], (float)th[2]));
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            assert_true(fabs(m.m[i][j] - t.m[i][j]) < 1e-6);
        }
    }
}

static void test_round_trip(void **state)
{
    (void)state;
    double worst_mag = 0, worst_acc = 0;
    for (int n = 0; n < 500; n++) {
        struct ref_axis ma = random_axis(2.0), aa = random_axis(0.030);
        struct factory_params p;
        factory_params_nominal(&p);
        p.mag = to_params(&ma);
        p.acc = to_params(&aa);
        assert_true(factory_params_valid(&p));

        /* Corrected vectors: an Earth-like field and a unit gravity in varied directions. */
        rvec m1 = rvec3(48.0 * urand(), 48.0 * urand(), 48.0 * urand());
        rvec a1 = rvec3(urand(), urand(), urand());
        double an = sqrt(a1.v[0] * a1.v[0] + a1.v[1] * a1.v[1] + a1.v[2] * a1.v[2]);
        double mn = sqrt(m1.v[0] * m1.v[0] + m1.v[1] * m1.v[1] + m1.v[2] * m1.v[2]);
        if (an < 0.2 || mn < 10.0) {
            continue;
        }
        for (int i = 0; i < 3; i++) {
            a1.v[i] /= an;
        }
        vec3f_t mag_raw = to_f(ref_raw(ma.k, ma.o, ma.th, m1));
        vec3f_t acc_raw = to_f(ref_raw(aa.k, aa.o, aa.th, a1));

        double em = rel_err(factory_apply_mag(&p, mag_raw), m1);
        double ea = rel_err(factory_apply_acc(&p, acc_raw), a1);
        double eax = rel_err(factory_apply_axis(&p.mag, mag_raw), m1);
        assert_true(em < 1e-4);
        assert_true(ea < 1e-4);
        assert_true(eax < 1e-4);
        worst_mag = fmax(worst_mag, em);
        worst_acc = fmax(worst_acc, ea);
    }
    print_message("factory round trip (gains 5%%, offsets 2 uT / 30 mg, 1 deg): worst rel err mag %.2e acc %.2e\n",
                  worst_mag, worst_acc);
}

/* The alignment rotation is applied last to the magnetometer only. */
static void test_alignment(void **state)
{
    (void)state;
    struct ref_axis ma = random_axis(2.0);
    struct factory_params p;
    factory_params_nominal(&p);
    p.mag = to_params(&ma);
    rmat al = ref_rot_zyx(0.7, -0.4, 1.1); /* a small misalignment, degrees */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            p.mag_to_acc.m[i][j] = (float)al.m[i][j];
        }
    }
    assert_true(factory_params_valid(&p));
    rvec m1 = rvec3(20.0, -5.0, 42.0);
    vec3f_t raw = to_f(ref_raw(ma.k, ma.o, ma.th, m1));
    assert_true(rel_err(factory_apply_mag(&p, raw), rmat_mulv(al, m1)) < 1e-4);
    /* The accelerometer is not rotated. */
    vec3f_t g = factory_apply_acc(&p, vec3f(0.1f, 0.2f, 0.97f));
    assert_true(g.x == 0.1f && g.y == 0.2f && g.z == 0.97f);
}

static void test_nominal_identity(void **state)
{
    (void)state;
    struct factory_params p;
    factory_params_nominal(&p);
    assert_true(factory_params_valid(&p));
    const vec3f_t vs[] = {{12.5f, -3.25f, 40.0f}, {0, 0, 0}, {-1e4f, 1e-3f, 7.0f}};
    for (int i = 0; i < 3; i++) {
        vec3f_t m = factory_apply_mag(&p, vs[i]), a = factory_apply_acc(&p, vs[i]);
        assert_true(m.x == vs[i].x && m.y == vs[i].y && m.z == vs[i].z);
        assert_true(a.x == vs[i].x && a.y == vs[i].y && a.z == vs[i].z);
    }
    assert_true(p.mag.gain.x == 1.0f && p.acc.gain.z == 1.0f && p.mag.offset.y == 0.0f);
    assert_true(p.acc.nonorth_rad.x == 0.0f && p.mag_to_acc.m[1][1] == 1.0f && p.mag_to_acc.m[0][1] == 0.0f);
}

static void test_valid_rejects(void **state)
{
    (void)state;
    struct factory_params base, p;
    factory_params_nominal(&base);
    base.mag.gain = vec3f(1.05f, 0.95f, 1.0f);
    base.mag.offset = vec3f(150.0f, -150.0f, 2.0f);
    base.acc.offset = vec3f(0.4f, -0.4f, 0.0f);
    base.acc.nonorth_rad = vec3f(0.15f, -0.15f, 0.0f); /* 8.6° */
    assert_true(factory_params_valid(&base));

    float *fields[] = {&p.mag.gain.x, &p.mag.offset.y, &p.mag.nonorth_rad.z, &p.acc.gain.y,
                       &p.acc.offset.z, &p.acc.nonorth_rad.x, &p.mag_to_acc.m[1][2]};
    for (unsigned i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        const float bad[] = {NAN, INFINITY, -INFINITY};
        for (int b = 0; b < 3; b++) {
            p = base;
            *fields[i] = bad[b];
            assert_false(factory_params_valid(&p));
        }
    }
    const struct {
        float *f;
        float v;
    } out[] = {{&p.mag.gain.x, 0.45f}, {&p.mag.gain.y, 2.1f},  {&p.acc.gain.z, 0.0f},
               {&p.mag.offset.x, 250.0f}, {&p.mag.offset.z, -201.0f}, {&p.acc.offset.y, 0.6f},
               {&p.acc.offset.x, -0.51f}, {&p.mag.nonorth_rad.y, 0.18f}, {&p.acc.nonorth_rad.z, -0.2f}};
    for (unsigned i = 0; i < sizeof out / sizeof out[0]; i++) {
        p = base;
        *out[i].f = out[i].v;
        assert_false(factory_params_valid(&p));
    }
    /* Alignments that are not rotations: scaled, sheared, reflected, zero. */
    p = base;
    p.mag_to_acc.m[0][0] = 1.1f;
    assert_false(factory_params_valid(&p));
    p = base;
    p.mag_to_acc.m[0][1] = 0.1f;
    assert_false(factory_params_valid(&p));
    p = base;
    p.mag_to_acc.m[2][2] = -1.0f;
    assert_false(factory_params_valid(&p));
    p = base;
    p.mag_to_acc = (mat3f_t){{{0}}};
    assert_false(factory_params_valid(&p));
    /* A proper 90° rotation is fine. */
    p = base;
    p.mag_to_acc = (mat3f_t){{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}};
    assert_true(factory_params_valid(&p));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nonorth_matrix),   cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_alignment),        cmocka_unit_test(test_nominal_identity),
        cmocka_unit_test(test_valid_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
