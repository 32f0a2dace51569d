// The streamed (O(1)) dip-invariant rotation step, float32, against a per-sample
// Gauss-Newton in double precision written with Eigen (every sample stored, b/|b| and g/|g|
// normalised exactly), and both against the true rotation. Continuous tumbles with hand-held
// linear acceleration: the rotation must come from every sample, not from still moments.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <Eigen/Dense>
extern "C" {   // calib/ headers are plain C without C++ guards
#include "calib/cal_rotation_acc.h"
#include "synth.h"
}

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d expmap(const Vector3d &w)
{
    double th = w.norm();
    return th == 0.0 ? Matrix3d::Identity() : Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

// Reference: min Σ (gᵢᵀ R bᵢ/|bᵢ| − s)² over R, s by Gauss-Newton on all samples.
Matrix3d ref_rotation(const std::vector<Vector3d> &bu, const std::vector<Vector3d> &gu)
{
    Matrix3d r = Matrix3d::Identity();
    double s = 0.0;
    for (size_t i = 0; i < bu.size(); i++) s += bu[i].dot(gu[i]) / static_cast<double>(bu.size());
    for (int it = 0; it < 30; it++) {
        Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
        Eigen::Vector4d jtr = Eigen::Vector4d::Zero();
        for (size_t i = 0; i < bu.size(); i++) {
            Vector3d gb = r.transpose() * gu[i];
            Eigen::Vector4d j;
            j << bu[i].cross(gb), -1.0;
            jtj += j * j.transpose();
            jtr += j * (gb.dot(bu[i]) - s);
        }
        Eigen::Vector4d step = jtj.ldlt().solve(-jtr);
        r = r * expmap(step.head<3>());
        s += step(3);
        if (step.norm() < 1e-13) break;
    }
    return r;
}

double angle_deg(const Matrix3d &a, const Matrix3d &b)
{
    double c = std::clamp(0.5 * ((a.transpose() * b).trace() - 1.0), -1.0, 1.0);
    return std::acos(c) * 180.0 / M_PI;
}

Matrix3d to_eigen(const double m[3][3])
{
    Matrix3d e;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) e(i, j) = m[i][j];
    return e;
}

struct Outcome {
    double vs_ref_deg, vs_truth_deg, rms, se_deg;
    int axes;
};

// One tumble: n samples of a hand tumble to ±tilt_deg, linear acceleration of lin_mg RMS
// per axis (smooth: a random walk low-passed to ~1 Hz), noise on both sensors.
Outcome tumble(unsigned long long seed, int n, double tilt_deg, double lin_mg)
{
    struct synth_rng rng;
    synth_seed(&rng, seed);
    struct synth_ranges ranges;
    synth_default_ranges(&ranges);
    ranges.noise_max_ut = 0.05;
    struct synth_distortion d;
    synth_random_distortion(&rng, &ranges, &d);
    mat3f_t w;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) w.m[i][j] = static_cast<float>(d.w[i][j]);
    const vec3f_t h = vec3f(static_cast<float>(d.h[0]), static_cast<float>(d.h[1]), static_cast<float>(d.h[2]));
    struct cal_rotation_acc acc;
    cal_rotation_acc_init(&acc, static_cast<float>(d.field_ut));
    std::vector<Vector3d> bu, gu;
    const Matrix3d wd = to_eigen(d.w);
    const Vector3d hd(d.h[0], d.h[1], d.h[2]);
    double ph = synth_uniform(&rng, 0.0, 360.0), f1 = synth_uniform(&rng, 0.3, 0.5),
           f2 = synth_uniform(&rng, 0.2, 0.3);
    Vector3d lin = Vector3d::Zero();
    const double alpha = 0.12;   // 50 Hz samples, ~1 Hz corner
    const double drive = lin_mg * 1e-3 * std::sqrt((2.0 - alpha) / alpha);
    for (int i = 0; i < n; i++) {
        double t = i / 50.0;
        double c[3][3], b[3], g[3], m1[3];
        synth_euler_to_c(ph + 25.0 * t, tilt_deg * std::sin(2 * M_PI * f1 * t / 10.0),
                         tilt_deg * std::sin(2 * M_PI * f2 * t / 10.0 + 1.0), c);
        synth_body(&d, c, b, g);
        synth_measure(&d, b, d.noise_ut, &rng, m1);
        for (int k = 0; k < 3; k++) lin(k) = (1.0 - alpha) * lin(k) + alpha * drive * synth_gauss(&rng);
        // body-frame accelerometer = Cᵀ·((0,0,1) − a_ned): the linear part rotated into the body
        Vector3d a_body = Vector3d(g[0], g[1], g[2]) - to_eigen(c).transpose() * lin;
        for (int k = 0; k < 3; k++) a_body(k) += 2e-4 * synth_gauss(&rng);
        vec3f_t mf = vec3f(static_cast<float>(m1[0]), static_cast<float>(m1[1]), static_cast<float>(m1[2]));
        vec3f_t af = vec3f(static_cast<float>(a_body(0)), static_cast<float>(a_body(1)), static_cast<float>(a_body(2)));
        assert_int_equal(cal_rotation_acc_add(&acc, mf, af), CAL_OK);
        if (std::fabs(a_body.norm() - 1.0) <= CAL_ROTATION_ACC_GATE_G) {   // the same samples
            bu.push_back((wd * (Vector3d(m1[0], m1[1], m1[2]) - hd)).normalized());
            gu.push_back(a_body.normalized());
        }
    }
    struct cal_rotation_result rr;
    float se = 0.0f;
    assert_int_equal(cal_rotation_acc_solve(&acc, &w, h, static_cast<float>(d.field_ut), 8, &rr, &se), CAL_OK);
    Matrix3d rf;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) rf(i, j) = rr.r.m[i][j];
    Matrix3d rref = ref_rotation(bu, gu);
    if (getenv("ROT_VERBOSE"))
        std::printf("seed %llu dip %.0f se %.4f rms %.4f truth %.4f ref %.4f\n", seed, d.dip_deg, se, rr.residual_rms,
                    angle_deg(rf, to_eigen(d.r)), angle_deg(rf, rref));
    return {angle_deg(rf, rref), angle_deg(rf, to_eigen(d.r)), rr.residual_rms, se, rr.observed_axes};
}

void test_streamed_equals_per_sample(void **state)
{
    (void)state;
    double worst_ref = 0.0, worst_truth = 0.0, worst_ratio = 0.0;
    for (unsigned long long seed = 1; seed <= 60; seed++) {
        Outcome o = tumble(seed, 3000, 75.0, 20.0);
        assert_int_equal(o.axes, 3);
        worst_ref = std::max(worst_ref, o.vs_ref_deg);
        worst_truth = std::max(worst_truth, o.vs_truth_deg);
        worst_ratio = std::max(worst_ratio, o.vs_truth_deg / o.se_deg);
    }
    std::printf("streamed rotation, 60 tumbles (±75°, 20 mg): worst vs double per-sample %.4f°, vs truth %.4f°, "
                "worst error / reported standard error %.2f\n", worst_ref, worst_truth, worst_ratio);
    // The streamed moments (b/M for b/|b|, float32) agree with the per-sample double solve
    // far inside the disturbance's own effect, and the reported standard error is honest
    // (a 3-axis error within 3.5 σ of its worst axis).
    assert_true(worst_ref < 0.03);
    assert_true(worst_ratio < 3.5);
    // Calm tumbles: the rotation to a few hundredths of a degree.
    double calm = 0.0;
    for (unsigned long long seed = 1; seed <= 20; seed++) calm = std::max(calm, tumble(seed, 3000, 75.0, 1.0).vs_truth_deg);
    std::printf("calm tumbles (1 mg): worst vs truth %.4f°\n", calm);
    assert_true(calm < 0.05);
}

// Linear acceleration shows in the dip residual: the caller's usability limit sees it.
void test_residual_tracks_linear_acceleration(void **state)
{
    (void)state;
    Outcome calm = tumble(7, 3000, 75.0, 2.0), shaken = tumble(7, 3000, 75.0, 40.0);
    std::printf("dip residual RMS: 2 mg %.4f, 40 mg %.4f\n", calm.rms, shaken.rms);
    assert_true(calm.rms < 0.005);
    assert_true(shaken.rms > 0.02);
}

void test_too_few_and_invalid(void **state)
{
    (void)state;
    struct cal_rotation_acc acc;
    cal_rotation_acc_init(&acc, 50.0f);
    assert_int_equal(cal_rotation_acc_add(&acc, vec3f(NAN, 0, 0), vec3f(0, 0, 1)), CAL_FAIL_INVALID_INPUT);
    assert_int_equal(cal_rotation_acc_add(&acc, vec3f(20, 0, 40), vec3f(0, 0, 0)), CAL_FAIL_INVALID_INPUT);
    assert_int_equal(cal_rotation_acc_add(&acc, vec3f(20, 0, 40), vec3f(0, 0, 1.2f)), CAL_OK);   // a jolt: skipped
    assert_int_equal(acc.h.count, 0);
    assert_int_equal(acc.h.skipped, 1);
    mat3f_t w = mat3f_identity();
    struct cal_rotation_result rr;
    assert_int_equal(cal_rotation_acc_solve(&acc, &w, vec3f(0, 0, 0), 50.0f, 8, &rr, nullptr),
                     CAL_FAIL_TOO_FEW_POINTS);
}

}  // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_streamed_equals_per_sample),
        cmocka_unit_test(test_residual_tracks_linear_acceleration),
        cmocka_unit_test(test_too_few_and_invalid),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
