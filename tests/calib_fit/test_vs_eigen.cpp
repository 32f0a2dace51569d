// The float32 space calibration against the double-precision Eigen reference on thousands
// of random distortions (the ranges), and both against the true distortion.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "eigen_reference.hpp"
extern "C" {   // calib/ headers are plain C without C++ guards
#include "space_case.h"
}

// cmocka last: it defines macros (fail, ...) that clash with the C++ library.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

namespace {

struct Worst {
    double h = 0, w = 0, heading = 0;
    void take(double dh, double dw, double dhead)
    {
        h = std::max(h, dh);
        w = std::max(w, dw);
        heading = std::max(heading, dhead);
    }
};

void to_c(const Eigen::Matrix3d &a, const Eigen::Vector3d &c, double ao[3][3], double co[3])
{
    for (int i = 0; i < 3; i++) {
        co[i] = c(i);
        for (int j = 0; j < 3; j++) ao[i][j] = a(i, j);
    }
}

// Max heading difference (deg) between two corrections over the grid of space_case.c.
double heading_diff(const synth_distortion &d, const double a1[3][3], const double c1[3],
                    const double a2[3][3], const double c2[3])
{
    double worst = 0;
    for (int hi = 0; hi < 24; hi++) {
        for (int pi = -2; pi <= 2; pi++) {
            for (int ri = -2; ri <= 2; ri++) {
                double cm[3][3], b[3], g[3], m1[3], x[3], y[3];
                synth_euler_to_c(15.0 * hi, 30.0 * pi, 30.0 * ri, cm);
                synth_body(&d, cm, b, g);
                synth_measure(&d, b, 0.0, nullptr, m1);
                for (int i = 0; i < 3; i++) {
                    x[i] = a1[i][0] * m1[0] + a1[i][1] * m1[1] + a1[i][2] * m1[2] + c1[i];
                    y[i] = a2[i][0] * m1[0] + a2[i][1] * m1[1] + a2[i][2] * m1[2] + c2[i];
                }
                worst = std::max(worst, std::fabs(synth_angle_diff_deg(synth_heading_deg(g, x),
                                                                       synth_heading_deg(g, y))));
            }
        }
    }
    return worst;
}

void test_float_vs_eigen(void **)
{
    synth_rng rng;
    synth_seed(&rng, 2024);
    synth_ranges rg;
    synth_default_ranges(&rg);
    cal_space_options opt;
    cal_space_options_default(&opt);
    static space_case sc;
    const int cases = 2000;
    Worst fvd, fvt, dvt;   // float vs double, float vs truth, double vs truth
    double worst_tilt_f = 0, worst_tilt_d = 0, rms_f = 0, rms_d = 0;
    int failed = 0;
    for (int k = 0; k < cases; k++) {
        synth_random_distortion(&rng, &rg, &sc.d);
        space_case_icosa(&sc, &rng, 0.0003, 1);
        opt.expected_field_ut = static_cast<float>(sc.d.field_ut);
        cal_result res;
        enum cal_reason why = cal_space_solve(&sc.acc, sc.buf.mag_ut, sc.buf.acc_g, sc.buf.n, &opt, &res);
        std::vector<Eigen::Vector3d> m, g;
        for (int i = 0; i < sc.n; i++) {
            // The reference sees the float-rounded inputs: only the arithmetic differs.
            m.emplace_back(sc.buf.mag_ut[i].x, sc.buf.mag_ut[i].y, sc.buf.mag_ut[i].z);
            g.emplace_back(sc.buf.acc_g[i].x, sc.buf.acc_g[i].y, sc.buf.acc_g[i].z);
        }
        RefSolution ref = ref_space_solve(m, g, sc.d.field_ut);
        if (why != CAL_OK || !ref.ok) {
            printf("case %d: float %s, ref %d\n", k, cal_reason_name(why), ref.ok);
            failed++;
            continue;
        }
        Eigen::Vector3d hf(res.hard_iron_ut.x, res.hard_iron_ut.y, res.hard_iron_ut.z);
        Eigen::Vector3d ht(sc.d.h[0], sc.d.h[1], sc.d.h[2]);
        Eigen::Matrix3d wf, wt;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                wf(i, j) = res.soft_w.m[i][j];
                wt(i, j) = sc.d.w[i][j];
            }
        double af[3][3], cf[3], ad[3][3], cd[3];
        Eigen::Matrix3d afm;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) afm(i, j) = res.params.a.m[i][j];
        to_c(afm, Eigen::Vector3d(res.params.c.x, res.params.c.y, res.params.c.z), af, cf);
        to_c(ref.a(), -ref.a() * ref.h, ad, cd);
        heading_errors ef, ed;
        heading_error_grid(&sc.d, af, cf, &ef);
        heading_error_grid(&sc.d, ad, cd, &ed);
        fvd.take((hf - ref.h).cwiseAbs().maxCoeff(), (wf - ref.w).cwiseAbs().maxCoeff(),
                 heading_diff(sc.d, af, cf, ad, cd));
        fvt.take((hf - ht).cwiseAbs().maxCoeff(), (wf - wt).cwiseAbs().maxCoeff(), ef.level_max_deg);
        dvt.take((ref.h - ht).cwiseAbs().maxCoeff(), (ref.w - wt).cwiseAbs().maxCoeff(), ed.level_max_deg);
        worst_tilt_f = std::max(worst_tilt_f, ef.tilt_max_deg);
        worst_tilt_d = std::max(worst_tilt_d, ed.tilt_max_deg);
        rms_f += ef.tilt_rms_deg * ef.tilt_rms_deg;
        rms_d += ed.tilt_rms_deg * ed.tilt_rms_deg;
    }
    rms_f = std::sqrt(rms_f / (cases - failed));
    rms_d = std::sqrt(rms_d / (cases - failed));
    printf("%d random distortions (h <= 1.2F, gains 0.7-1.3, offdiag 0.15, rot 3 deg, noise <= 200 nT,\n"
           "F 22-65 uT, dip +-80), 12 icosahedral points; %d refused\n", cases, failed);
    printf("  float32 vs Eigen double: worst |dh| %.2e uT, |dW| %.2e, heading %.2e deg\n",
           fvd.h, fvd.w, fvd.heading);
    printf("  float32 vs truth: worst |dh| %.3f uT, |dW| %.4f, level heading %.3f deg, tilted %.3f deg, RMS %.3f deg\n",
           fvt.h, fvt.w, fvt.heading, worst_tilt_f, rms_f);
    printf("  double  vs truth: worst |dh| %.3f uT, |dW| %.4f, level heading %.3f deg, tilted %.3f deg, RMS %.3f deg\n",
           dvt.h, dvt.w, dvt.heading, worst_tilt_d, rms_d);
    assert_int_equal(failed, 0);
    // Float32 arithmetic must be negligible next to the noise-driven error.
    assert_true(fvd.h < 5e-3);
    assert_true(fvd.w < 5e-4);
    assert_true(fvd.heading < 0.01);
    // And the float solver no worse than the reference against the truth.
    assert_true(rms_f < 1.05 * rms_d + 1e-3);
}

}  // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_float_vs_eigen),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
