// test_scenario_cli.cpp — scenario-gen's command line and files: error messages with line
// numbers, determinism by seed, noise levels, --set/--line, saturation, timing, the hold
// list, and the bundled scenarios (including the seed-paper example's ~12 deg error).
#include "scenario_test_support.h"

#include <dirent.h>

using sgt::Csv;
using sgt::expect_near;

namespace {

struct BadCase {
    const char *text;
    const char *where;    // expected "<file>:<line>:" suffix, or "--set key:"
    const char *extra;    // extra CLI args
};

void bad_scenario_lines_report_their_line(void **state)
{
    (void)state;
    const BadCase cases[] = {
        {"rate_hz 50\nfoo 1\nhold 0 0 0 1\n", ":2:", ""},
        {"hold 0 0 0\n", ":1:", ""},
        {"rate_hz 50\n\n# comment\nhold 0 95 0 1\n", ":4:", ""},
        {"field 50 abc 3\nhold 0 0 0 1\n", ":1:", ""},
        {"field 50 60\nhold 0 0 0 1\n", ":1:", ""},
        {"mount +X +X\nhold 0 0 0 1\n", ":1:", ""},
        {"mount 24\nhold 0 0 0 1\n", ":1:", ""},
        {"hold 0 0 0 1\nsweep 0 100 30 0 0 1 1\n", ":2:", ""},
        {"rate_hz 50\nrate_hz 20\nhold 0 0 0 1\n", ":2:", ""},
        {"soft_iron 1 0 0 0 1 0 0 0 0\nhold 0 0 0 1\n", ":1:", ""},
        {"hold 0 0 0 1\n\nmag_factory gain 1 1\n", ":3:", ""},
        {"acc_factory align_deg 50 1 1\nhold 0 0 0 1\n", ":1:", ""},
        {"temperature 25 0.1 -3\nhold 0 0 0 1\n", ":1:", ""},
        {"hold 0 0 0 -1\n", ":1:", ""},
        {"hold 0 0 0 1e999\n", ":1:", ""},
        {"hold 0 0 0 1\nrotate 10 0\n", ":2:", ""},
        {"hold 0 0 0 1\nrotate 10 20 75\n", ":2:", ""},
        {"hold 0 0 0 1\nrotate 10 20 95 75\n", ":2:", ""},
        {"hold 0 0 0 1\nwobble 2 0 0\n", ":2:", ""},
        {"hold 0 0 0 1\ndeck 10 0 0 0\n", ":2:", ""},
        {"hold 0 0 0 1\ndeck 50 0.1 0 0\n", ":2:", ""},
        {"hold 0 0 0 1\ndeck 10 0.1 6\n", ":2:", ""},
        {"noise -1 0 0\nhold 0 0 0 1\n", ":1:", ""},
        {"seed 1.5\nhold 0 0 0 1\n", ":1:", ""},
        {"# nothing but comments\n", "", ""},
        {"hold 0 0 0 1\n", "--set notakey:", "--set notakey=1"},
        {"hold 0 0 0 1\n", "--set field:", "--set field=1,2"},
        {"hold 0 0 0 1\n", "--set hold:", "--set hold=0,0,0,1"},
    };
    int n = 0;
    for (const BadCase &c : cases) {
        const std::string tag = "bad" + std::to_string(n++);
        const std::string scn = sgt::write_file(tag + ".scn", c.text);
        std::string err;
        const int rc = sgt::run_gen("'" + scn + "' --log '" + sgt::out_path(tag + ".log.csv") + "' " + c.extra,
                                    tag, &err);
        if (rc != 1) {
            fail_msg("case %d: exit %d, want 1 (stderr: %s)", n - 1, rc, err.c_str());
        }
        const std::string want = (std::string(c.where).rfind("--set", 0) == 0) ? c.where : scn + c.where;
        if (err.find(want) == std::string::npos) {
            fail_msg("case %d: stderr lacks '%s': %s", n - 1, want.c_str(), err.c_str());
        }
    }
    // Usage errors and unreadable files are errors too.
    std::string err;
    assert_int_equal(sgt::run_gen("'" + sgt::out_path("bad0.scn") + "'", "nolog", &err), 2);
    assert_true(err.find("--log") != std::string::npos);
    assert_int_not_equal(sgt::run_gen("/nonexistent.scn --log /dev/null", "nofile", &err), 0);
    assert_true(err.find("/nonexistent.scn") != std::string::npos);
    assert_int_equal(sgt::run_gen("--bogus --log /dev/null", "bogus", &err), 2);
}

const char kNoisy[] =
    "rate_hz 50\nfield 50 60 -4\nnoise 20 0.2 0.01\ntemperature 20 0.5\nt0 100\n"
    "hold 30 10 -5 10\n";

void same_seed_same_data_other_seed_other_noise(void **state)
{
    (void)state;
    sgt::generate("det_a", kNoisy);
    sgt::generate("det_b", kNoisy);
    sgt::generate("det_c", kNoisy, "--seed 2");
    sgt::generate("det_clean", std::string(kNoisy) + "", "--set noise=0,0,0");
    const Csv a = sgt::read_csv(sgt::out_path("det_a.log.csv"));
    const Csv b = sgt::read_csv(sgt::out_path("det_b.log.csv"));
    const Csv c = sgt::read_csv(sgt::out_path("det_c.log.csv"));
    const Csv clean = sgt::read_csv(sgt::out_path("det_clean.log.csv"));
    assert_true(a.rows == b.rows);
    assert_false(a.rows == c.rows);
    assert_int_equal(a.rows.size(), 500);
    assert_string_equal(c.header_word("seed").c_str(), "2");

    // Noise statistics against the clean run: sigma as configured (mag 20 nT, acc 0.2 mg,
    // temp 0.01 C), zero mean. 500 samples: sigma estimate within ~10%.
    double sm[3] = {0, 0, 0}, sa[3] = {0, 0, 0}, st = 0, mm[3] = {0, 0, 0};
    const size_t n = a.rows.size();
    for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d dm = a.mag(i) - clean.mag(i);
        const Eigen::Vector3d da = a.acc(i) - clean.acc(i);
        for (int k = 0; k < 3; ++k) {
            sm[k] += dm(k) * dm(k);
            sa[k] += da(k) * da(k);
            mm[k] += dm(k);
        }
        const double dt = a.at(i, "temp_C") - clean.at(i, "temp_C");
        st += dt * dt;
        // Temperature ramp 0.5 C/s from t0.
        expect_near(clean.at(i, "temp_C"), 20.0 + 0.5 * (clean.at(i, "t_s") - 100.0), 1e-3, "ramp", i);
    }
    for (int k = 0; k < 3; ++k) {
        expect_near(std::sqrt(sm[k] / n), 0.020, 0.002, "mag noise sigma (uT)", static_cast<size_t>(k));
        expect_near(std::sqrt(sa[k] / n), 0.0002, 0.00002, "acc noise sigma (g)", static_cast<size_t>(k));
        expect_near(mm[k] / n, 0.0, 4.0 * 0.020 / std::sqrt(500.0), "mag noise mean", static_cast<size_t>(k));
    }
    expect_near(std::sqrt(st / n), 0.01, 0.0015, "temp noise sigma", 0);
}

void set_overrides_and_line_directives(void **state)
{
    (void)state;
    sgt::generate("set_field", "field 50 60 0\nhold 0 0 0 1\nmove 100 30 20 1\n", "--set field=22,75,3");
    const Csv log = sgt::read_csv(sgt::out_path("set_field.log.csv"));
    const Csv truth = sgt::read_csv(sgt::out_path("set_field.truth.csv"));
    for (size_t i = 0; i < log.rows.size(); ++i) {
        expect_near(log.mag(i).norm(), 22.0, 2e-4, "|mag| after --set field", i);
        const double ang = std::acos(log.mag(i).dot(log.acc(i)) / (log.mag(i).norm() * log.acc(i).norm()));
        expect_near(ang / sgt::kDeg, 15.0, 2e-3, "90 - dip after --set", i);
        expect_near(sgt::wrap180(truth.at(i, "heading_true_deg") - truth.at(i, "heading_mag_deg")), 3.0, 2e-6,
                    "declination after --set", i);
    }
    // A scenario made only of --line directives; a setting that the file lacks is added.
    const int rc = sgt::run_gen("--line 'rate_hz 10' --line 'hold 90 0 0 1' --set field=40,0,0 --log '" +
                                    sgt::out_path("lines.log.csv") + "'",
                                "lines");
    assert_int_equal(rc, 0);
    const Csv lines = sgt::read_csv(sgt::out_path("lines.log.csv"));
    assert_int_equal(lines.rows.size(), 10);
    // Heading 90, dip 0: the field lies along -Y of a level board facing east.
    expect_near((lines.mag(0) - Eigen::Vector3d(0, -40, 0)).norm(), 0.0, 2e-4, "field facing east", 0);
}

void saturation_clips_and_warns(void **state)
{
    (void)state;
    std::string err;
    const std::string scn = sgt::write_file("clip.scn", "field 50 60 0\nclip 30 0.9\nhold 0 0 0 1\n");
    assert_int_equal(sgt::run_gen("'" + scn + "' --log '" + sgt::out_path("clip.log.csv") + "'", "clip", &err), 0);
    assert_true(err.find("saturated") != std::string::npos);
    const Csv log = sgt::read_csv(sgt::out_path("clip.log.csv"));
    for (size_t i = 0; i < log.rows.size(); ++i) {
        expect_near(log.mag(i)(2), 30.0, 0.0, "mag z clipped to 30 uT", i);   // true 43.3
        expect_near(log.mag(i)(0), 25.0, 1e-4, "mag x unclipped", i);
        expect_near(log.acc(i)(2), 0.9, 0.0, "acc z clipped to 0.9 g", i);
    }
}

void timing_truth_and_hold_list_agree(void **state)
{
    (void)state;
    const std::string scn =
        sgt::write_file("timing.scn", "rate_hz 25\nt0 12.5\nhold 10 0 0 1\nmove 40 10 0 0.6\n"
                                      "sweep 40 100 30 10 0 0.8 0.4\nturn 2 45\n");
    const int rc = sgt::run_gen("'" + scn + "' --log '" + sgt::out_path("timing.log.csv") + "' --truth '" +
                                    sgt::out_path("timing.truth.csv") + "' --holds '" +
                                    sgt::out_path("timing.holds.csv") + "'",
                                "timing");
    assert_int_equal(rc, 0);
    const Csv log = sgt::read_csv(sgt::out_path("timing.log.csv"));
    const Csv truth = sgt::read_csv(sgt::out_path("timing.truth.csv"));
    const Csv holds = sgt::read_csv(sgt::out_path("timing.holds.csv"));
    // 1 + 0.6 + (0.8 + 0.4 + 0.8 + 0.4 + 0.8) + 2 = 6.8 s at 25 Hz = 170 samples.
    assert_int_equal(log.rows.size(), 170);
    assert_int_equal(truth.rows.size(), 170);
    for (size_t i = 0; i < log.rows.size(); ++i) {
        expect_near(log.at(i, "t_s"), 12.5 + static_cast<double>(i) / 25.0, 1e-6, "t_s = t0 + n/rate", i);
    }
    // Holds: the initial hold and three sweep stops at 40, 70, 100.
    assert_int_equal(holds.rows.size(), 4);
    const double want_heading[4] = {10, 40, 70, 100};
    const double want_start[4] = {12.5, 14.1, 15.3, 16.5};
    for (size_t h = 0; h < 4; ++h) {
        expect_near(holds.at(h, "heading_mag_deg"), want_heading[h], 1e-9, "hold heading", h);
        expect_near(holds.at(h, "t_start_s"), want_start[h], 1e-6, "hold start", h);
    }
    // Truth: static exactly inside the holds, at the hold's attitude; segment ids ascend.
    for (size_t i = 0; i < truth.rows.size(); ++i) {
        const double t = truth.at(i, "t_s");
        int in_hold = -1;
        for (size_t h = 0; h < holds.rows.size(); ++h) {
            if (t >= holds.at(h, "t_start_s") - 1e-9 && t < holds.at(h, "t_end_s") - 1e-9) {
                in_hold = static_cast<int>(h);
            }
        }
        expect_near(truth.at(i, "static"), in_hold >= 0 ? 1.0 : 0.0, 0.0, "static flag", i);
        if (in_hold >= 0) {
            const size_t h = static_cast<size_t>(in_hold);
            expect_near(truth.at(i, "heading_mag_deg"), holds.at(h, "heading_mag_deg"), 1e-6, "hold heading", i);
            expect_near(truth.at(i, "pitch_deg"), holds.at(h, "pitch_deg"), 1e-6, "hold pitch", i);
            expect_near(truth.at(i, "segment"), holds.at(h, "segment"), 0.0, "hold segment", i);
        }
        if (i > 0) {
            assert_true(truth.at(i, "segment") >= truth.at(i - 1, "segment"));
        }
        if (t >= 17.3 - 1e-9) {
            // turn: 45 deg/s from 100 deg, level pitch kept at 10.
            expect_near(sgt::wrap180(truth.at(i, "heading_mag_deg") - (100.0 + 45.0 * (t - 17.3))), 0.0, 1e-6,
                        "turn heading", i);
            expect_near(truth.at(i, "pitch_deg"), 10.0, 1e-9, "turn pitch", i);
        }
    }
}

// Uncorrected seed-style heading (eqs. 1-3) of the mean of a hold's samples.
double hold_heading(const Csv &log, double t0, double t1, const Eigen::Matrix3d &a, const Eigen::Vector3d &c)
{
    Eigen::Vector3d m = Eigen::Vector3d::Zero(), g = Eigen::Vector3d::Zero();
    int n = 0;
    for (size_t i = 0; i < log.rows.size(); ++i) {
        const double t = log.at(i, "t_s");
        if (t >= t0 && t < t1) {
            m += log.mag(i);
            g += log.acc(i);
            ++n;
        }
    }
    assert_true(n > 10);
    return sgt::attitude_by_vectors(g / n, a * (m / n) + c).heading_deg;
}

void example_has_twelve_deg_uncorrected_error(void **state)
{
    (void)state;
    const std::string scn = sgt::scenario_path("example_seed12.scn");
    const int rc = sgt::run_gen("'" + scn + "' --log '" + sgt::out_path("ex.log.csv") + "' --holds '" +
                                    sgt::out_path("ex.holds.csv") + "'",
                                "ex");
    assert_int_equal(rc, 0);
    const Csv log = sgt::read_csv(sgt::out_path("ex.log.csv"));
    const Csv holds = sgt::read_csv(sgt::out_path("ex.holds.csv"));
    assert_int_equal(holds.rows.size(), 36);
    const std::vector<double> av = log.header_values("onsite_A");
    const std::vector<double> cv = log.header_values("onsite_c");
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = av[static_cast<size_t>(i)];
    const Eigen::Vector3d c(cv[0], cv[1], cv[2]);
    double max_raw = 0.0, max_fixed = 0.0, max_raw_at = -1.0;
    for (size_t h = 12; h < 36; ++h) {
        const double ref = holds.at(h, "heading_mag_deg");
        const double t0 = holds.at(h, "t_start_s"), t1 = holds.at(h, "t_end_s");
        const double raw = sgt::wrap180(ref - hold_heading(log, t0, t1, Eigen::Matrix3d::Identity(),
                                                           Eigen::Vector3d::Zero()));
        const double fixed = sgt::wrap180(ref - hold_heading(log, t0, t1, a, c));
        if (h < 24 && std::fabs(raw) > max_raw) {
            max_raw = std::fabs(raw);
            max_raw_at = ref;
        }
        max_fixed = std::max(max_fixed, std::fabs(fixed));
    }
    print_message("example: uncorrected level max error %.2f deg at %.0f deg; with the true "
                  "on-site correction %.3f deg\n", max_raw, max_raw_at, max_fixed);
    assert_true(max_raw > 11.0 && max_raw < 13.0);
    assert_true(max_fixed < 0.05);

    // The 12 calibration holds determine the seed's eq. 10 quadric: the hold means (in
    // units of F) have a one-dimensional null space in the 10-column design matrix (eq. 10
    // is homogeneous up to the field scale), and that null vector gives A^T A and h.
    const double f_ut = 49.8;
    Eigen::MatrixXd design(12, 10);
    for (int h = 0; h < 12; ++h) {
        Eigen::Vector3d m = Eigen::Vector3d::Zero();
        int n = 0;
        for (size_t i = 0; i < log.rows.size(); ++i) {
            const double t = log.at(i, "t_s");
            if (t >= holds.at(static_cast<size_t>(h), "t_start_s") && t < holds.at(static_cast<size_t>(h), "t_end_s")) {
                m += log.mag(i);
                ++n;
            }
        }
        m /= n * f_ut;
        design.row(h) << m(0) * m(0), m(1) * m(1), m(2) * m(2), m(0) * m(1), m(0) * m(2), m(1) * m(2), m(0),
            m(1), m(2), 1.0;
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(design, Eigen::ComputeFullV);
    const Eigen::VectorXd sv = svd.singularValues();
    const Eigen::VectorXd v = svd.matrixV().col(9);
    Eigen::Matrix3d q;
    q << v(0), v(3) / 2, v(4) / 2, v(3) / 2, v(1), v(5) / 2, v(4) / 2, v(5) / 2, v(2);
    const Eigen::Vector3d centre = -0.5 * q.inverse() * Eigen::Vector3d(v(6), v(7), v(8));
    q /= centre.dot(q * centre) - v(9);   // (m - h)^T Q (m - h) = 1 in units of F
    const Eigen::Vector3d hard(-7.4, -1.5, 4.0);
    print_message("example: 12-point eq. 10 fit: conditioning %.3g, hard iron error %.3f uT, "
                  "A^T A error %.2e\n", sv(8) / sv(0), (centre * f_ut - hard).norm(), (q - a.transpose() * a).norm());
    assert_true(sv(8) / sv(0) > 0.01);
    assert_true((centre * f_ut - hard).norm() < 0.1);
    assert_true((q - a.transpose() * a).norm() < 0.005);

    // With the symmetric square root of the fitted A^T A (the paper's method, no truth
    // used) the sweeps read within the noise: the example is solvable to Table 6 accuracy.
    const Eigen::Matrix3d w = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(q).operatorSqrt();
    const Eigen::Vector3d wc = -w * (centre * f_ut);
    double max_fit = 0.0;
    for (size_t h = 12; h < 36; ++h) {
        const double ref = holds.at(h, "heading_mag_deg");
        const double err = sgt::wrap180(ref - hold_heading(log, holds.at(h, "t_start_s"), holds.at(h, "t_end_s"), w, wc));
        max_fit = std::max(max_fit, std::fabs(err));
    }
    print_message("example: heading error after the 12-point fit %.3f deg (max over both sweeps)\n", max_fit);
    assert_true(max_fit < 0.1);
}

void bundled_scenarios_generate_small_logs(void **state)
{
    (void)state;
    DIR *dir = opendir(SCENARIO_DIR);
    assert_non_null(dir);
    int count = 0;
    while (const dirent *e = readdir(dir)) {
        const std::string name = e->d_name;
        if (name.size() < 5 || name.substr(name.size() - 4) != ".scn") {
            continue;
        }
        const std::string tag = "bundled_" + name.substr(0, name.size() - 4);
        const int rc = sgt::run_gen("'" + sgt::scenario_path(name) + "' --log '" + sgt::out_path(tag + ".log.csv") +
                                        "' --truth '" + sgt::out_path(tag + ".truth.csv") + "'",
                                    tag);
        if (rc != 0) {
            fail_msg("%s: exit %d", name.c_str(), rc);
        }
        std::ifstream f(sgt::out_path(tag + ".log.csv"), std::ios::ate);
        const auto bytes = static_cast<long>(f.tellg());
        if (bytes <= 1000 || bytes > 2000000) {
            fail_msg("%s: log is %ld bytes", name.c_str(), bytes);
        }
        const Csv log = sgt::read_csv(sgt::out_path(tag + ".log.csv"));
        assert_int_equal(log.names.size(), 8);
        assert_string_equal(log.names[0].c_str(), "t_s");
        assert_string_equal(log.names[7].c_str(), "temp_C");
        for (size_t i = 1; i < log.rows.size(); ++i) {
            assert_true(log.at(i, "t_s") > log.at(i - 1, "t_s"));
        }
        ++count;
    }
    closedir(dir);
    assert_true(count >= 9);
}

}  // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bad_scenario_lines_report_their_line),
        cmocka_unit_test(same_seed_same_data_other_seed_other_noise),
        cmocka_unit_test(set_overrides_and_line_directives),
        cmocka_unit_test(saturation_clips_and_warns),
        cmocka_unit_test(timing_truth_and_hold_list_agree),
        cmocka_unit_test(example_has_twelve_deg_uncorrected_error),
        cmocka_unit_test(bundled_scenarios_generate_small_logs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
