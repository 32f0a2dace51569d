// test_scenario_physics.cpp — scenario-gen's physics against independent recomputation:
// field/gravity invariants, attitude recovered by vector geometry, the 24 mountings, the
// inverse factory model, the on-site correction, wobble and rotation coverage.
#include "scenario_test_support.h"

using sgt::Csv;
using sgt::expect_near;

namespace {

// Clean sensors, tilted holds, moves across north, a tumbling rotation and a tilted sweep.
const char kCleanProgram[] =
    "rate_hz 20\n"
    "field 48 55 7\n"
    "t0 5\n"
    "hold 350 0 0 1\n"
    "move 10 0 0 1        # across north: shortest path\n"
    "move 200 40 -30 2\n"
    "hold 200 40 -30 1\n"
    "move 300 -60 120 2\n"
    "rotate 20 40\n"
    "sweep 0 330 30 20 -10 0.5 0.5\n";

void clean_log_keeps_field_gravity_and_dip(void **state)
{
    (void)state;
    sgt::generate("clean", kCleanProgram);
    const Csv log = sgt::read_csv(sgt::out_path("clean.log.csv"));
    assert_true(log.rows.size() > 500);
    const double want_angle = 90.0 - 55.0;
    for (size_t i = 0; i < log.rows.size(); ++i) {
        const Eigen::Vector3d m = log.mag(i);
        const Eigen::Vector3d a = log.acc(i);
        expect_near(m.norm(), 48.0, 2e-4, "|mag| = F", i);
        expect_near(a.norm(), 1.0, 3e-6, "|acc| = 1 g", i);
        const double angle = std::acos(m.dot(a) / (m.norm() * a.norm())) / sgt::kDeg;
        expect_near(angle, want_angle, 1e-3, "angle(mag, acc) = 90 - dip", i);
        expect_near(log.at(i, "temp_C"), 25.0, 1e-9, "default temperature", i);
    }
}

void clean_log_attitude_matches_truth(void **state)
{
    (void)state;
    sgt::generate("clean_att", kCleanProgram);
    const Csv log = sgt::read_csv(sgt::out_path("clean_att.log.csv"));
    const Csv truth = sgt::read_csv(sgt::out_path("clean_att.truth.csv"));
    assert_int_equal(log.rows.size(), truth.rows.size());
    size_t tilted = 0;
    for (size_t i = 0; i < log.rows.size(); ++i) {
        expect_near(truth.at(i, "t_s"), log.at(i, "t_s"), 0.0, "truth and log share t_s", i);
        const sgt::Angles a = sgt::attitude_by_vectors(log.acc(i), log.mag(i));
        const double hm = truth.at(i, "heading_mag_deg");
        const double ht = truth.at(i, "heading_true_deg");
        const double pitch = truth.at(i, "pitch_deg");
        const double roll = truth.at(i, "roll_deg");
        assert_true(hm >= 0.0 && hm < 360.0 && ht >= 0.0 && ht < 360.0);
        assert_true(pitch >= -90.0 && pitch <= 90.0 && roll > -180.0 && roll <= 180.0);
        expect_near(sgt::wrap180(ht - hm), 7.0, 2e-6, "true = magnetic + declination", i);
        expect_near(a.pitch_deg, pitch, 2e-3, "pitch", i);
        if (std::fabs(pitch) < 85.0) {
            expect_near(sgt::wrap180(a.heading_deg - hm), 0.0, 2e-3, "magnetic heading", i);
            expect_near(sgt::wrap180(a.roll_deg - roll), 0.0, 2e-3, "roll", i);
        }
        tilted += std::fabs(pitch) > 30.0 ? 1 : 0;
        // The move 350 -> 10 takes the short way through north (t in [6, 7) s).
        const double t = truth.at(i, "t_s");
        if (t >= 6.0 && t < 7.0) {
            assert_true(hm >= 350.0 - 1e-9 || hm <= 10.0 + 1e-9);
        }
    }
    assert_true(tilted > 50);
}

// Mount index table built here from the ICD/mounting.h rule: index = 4·i(sx) + j.
const char *const kAxes[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

Eigen::Vector3d axis_vec(const std::string &name)
{
    for (int i = 0; i < 6; ++i) {
        if (name == kAxes[i]) {
            Eigen::Vector3d v = Eigen::Vector3d::Zero();
            v(i / 2) = (i % 2 == 0) ? 1.0 : -1.0;
            return v;
        }
    }
    fail_msg("bad axis %s", name.c_str());
    return Eigen::Vector3d::Zero();
}

void all_24_mounts_round_trip(void **state)
{
    (void)state;
    const std::string program =
        "rate_hz 10\nfield 50 60 -4\nhold 10 20 30 0.5\nmove 200 -40 100 1\nrotate 5 60\n";
    sgt::generate("mount_ref", program);
    const Csv ref = sgt::read_csv(sgt::out_path("mount_ref.log.csv"));
    std::vector<std::string> expected_names;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            if (i / 2 != j / 2) {
                expected_names.push_back(std::string(kAxes[i]) + "," + kAxes[j]);
            }
        }
    }
    assert_int_equal(expected_names.size(), 24);
    for (int k = 0; k < 24; ++k) {
        const std::string tag = "mount_" + std::to_string(k);
        sgt::generate(tag, program, "--set mount=" + std::to_string(k));
        const Csv log = sgt::read_csv(sgt::out_path(tag + ".log.csv"));
        const std::string name = log.header_word("mount");
        assert_string_equal(name.c_str(), expected_names[static_cast<size_t>(k)].c_str());
        Eigen::Matrix3d r;
        r.col(0) = axis_vec(name.substr(0, 2));
        r.col(1) = axis_vec(name.substr(3, 2));
        r.col(2) = r.col(0).cross(r.col(1));
        assert_int_equal(log.rows.size(), ref.rows.size());
        for (size_t i = 0; i < log.rows.size(); ++i) {
            expect_near((r * log.mag(i) - ref.mag(i)).norm(), 0.0, 2e-4, "R_mount * mag = carrier mag", i);
            expect_near((r * log.acc(i) - ref.acc(i)).norm(), 0.0, 2e-6, "R_mount * acc = carrier acc", i);
        }
        // The axis-name form gives the very same log.
        const std::string tag2 = tag + "_named";
        sgt::generate(tag2, program, "--set mount=" + name);
        const Csv named = sgt::read_csv(sgt::out_path(tag2 + ".log.csv"));
        assert_true(named.rows == log.rows);
    }
    // A non-identity mount really changes the sensor-frame readings.
    const Csv m5 = sgt::read_csv(sgt::out_path("mount_5.log.csv"));
    assert_true((m5.mag(0) - ref.mag(0)).norm() > 1.0);
}

Eigen::Matrix3d nonorth(double a_deg, double b_deg, double c_deg)
{
    const double a = a_deg * sgt::kDeg, b = b_deg * sgt::kDeg, c = c_deg * sgt::kDeg;
    Eigen::Matrix3d t;
    t << std::cos(a) * std::cos(c), 0, 0, std::cos(a) * std::sin(c), std::cos(b), 0, std::sin(a), std::sin(b), 1;
    return t;
}

Eigen::Matrix3d rx(double d) { return Eigen::AngleAxisd(d * sgt::kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d ry(double d) { return Eigen::AngleAxisd(d * sgt::kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rz(double d) { return Eigen::AngleAxisd(d * sgt::kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

void factory_errors_invert_exactly(void **state)
{
    (void)state;
    const std::string program = "rate_hz 10\nfield 50 60 -4\nhold 0 0 0 0.5\nmove 120 45 -20 1\nrotate 6 60\n";
    sgt::generate("fac_clean", program);
    sgt::generate("fac_err", std::string("mag_factory gain 1.05 0.95 1.02 offset 2 -2 1 nonorth_deg 1 -0.5 0.8 "
                                         "align_deg 0.5 -0.3 1.2\n"
                                         "acc_factory gain 0.98 1.03 1.01 offset 0.01 -0.02 0.015 "
                                         "nonorth_deg 0.3 -0.4 0.2\n") + program);
    const Csv clean = sgt::read_csv(sgt::out_path("fac_clean.log.csv"));
    const Csv err = sgt::read_csv(sgt::out_path("fac_err.log.csv"));
    const Eigen::Matrix3d tm = nonorth(1, -0.5, 0.8);
    const Eigen::Matrix3d ta = nonorth(0.3, -0.4, 0.2);
    const Eigen::Matrix3d align = rz(1.2) * ry(-0.3) * rx(0.5);
    const Eigen::Vector3d km(1.05, 0.95, 1.02), om(2, -2, 1);
    const Eigen::Vector3d ka(0.98, 1.03, 1.01), oa(0.01, -0.02, 0.015);
    assert_int_equal(clean.rows.size(), err.rows.size());
    double max_raw_diff = 0.0;
    for (size_t i = 0; i < err.rows.size(); ++i) {
        // The firmware's forward correction (seed eqs. 4/5 + alignment) recovers the truth.
        const Eigen::Vector3d m1 = align * (tm * (km.cwiseProduct(err.mag(i)) + om));
        const Eigen::Vector3d a1 = ta * (ka.cwiseProduct(err.acc(i)) + oa);
        expect_near((m1 - clean.mag(i)).norm(), 0.0, 3e-4, "factory-corrected mag", i);
        expect_near((a1 - clean.acc(i)).norm(), 0.0, 4e-6, "factory-corrected acc", i);
        max_raw_diff = std::max(max_raw_diff, (err.mag(i) - clean.mag(i)).norm());
    }
    assert_true(max_raw_diff > 2.0);  // the errors are really in the raw data
    const std::vector<double> g = err.header_values("gain");
    assert_true(g.size() >= 3 && g[0] == 1.05 && g[1] == 0.95 && g[2] == 1.02);
}

void onsite_correction_in_header_restores_field(void **state)
{
    (void)state;
    const std::string program = "rate_hz 10\nfield 50 60 -4\nhold 0 0 0 0.5\nmove 120 45 -20 1\nrotate 6 60\n";
    sgt::generate("ons_clean", program);
    sgt::generate("ons_iron", "hard_iron 10 -5 3\nsoft_iron 1.05 0.02 0 0.02 0.97 0.01 0 0.01 1.0\n" + program);
    const Csv clean = sgt::read_csv(sgt::out_path("ons_clean.log.csv"));
    const Csv iron = sgt::read_csv(sgt::out_path("ons_iron.log.csv"));
    const std::vector<double> av = iron.header_values("onsite_A");
    const std::vector<double> cv = iron.header_values("onsite_c");
    assert_int_equal(av.size(), 9);
    assert_int_equal(cv.size(), 3);
    Eigen::Matrix3d a, s;
    for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = av[static_cast<size_t>(i)];
    s << 1.05, 0.02, 0, 0.02, 0.97, 0.01, 0, 0.01, 1.0;
    const Eigen::Vector3d h(10, -5, 3), c(cv[0], cv[1], cv[2]);
    expect_near((a * s - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9, "A = S^-1", 0);
    expect_near((c + a * h).norm(), 0.0, 1e-7, "c = -A h", 0);
    double max_raw_err = 0.0;
    for (size_t i = 0; i < iron.rows.size(); ++i) {
        expect_near((a * iron.mag(i) + c - clean.mag(i)).norm(), 0.0, 3e-4, "A m1 + c = true field", i);
        max_raw_err = std::max(max_raw_err, std::fabs(iron.mag(i).norm() - 50.0));
        expect_near((iron.acc(i) - clean.acc(i)).norm(), 0.0, 0.0, "iron leaves accel alone", i);
    }
    assert_true(max_raw_err > 5.0);
}

void wobble_moves_attitude_and_adds_linear_acceleration(void **state)
{
    (void)state;
    sgt::generate("wob", "rate_hz 50\nfield 50 60 0\nhold 0 0 0 1\nwobble 3 1.5 0\nhold 45 10 5 3\n"
                         "wobble 2 1 50\nhold 90 -10 0 3\n");
    const Csv log = sgt::read_csv(sgt::out_path("wob.log.csv"));
    const Csv truth = sgt::read_csv(sgt::out_path("wob.truth.csv"));
    double max_dev = 0.0, max_lin = 0.0;
    for (size_t i = 0; i < log.rows.size(); ++i) {
        const double t = truth.at(i, "t_s");
        const double pitch = truth.at(i, "pitch_deg") * sgt::kDeg;
        const double roll = truth.at(i, "roll_deg") * sgt::kDeg;
        assert_true(truth.at(i, "static") == 1.0);  // holds stay "static" under tremor
        if (t < 4.0) {
            // Pure angular tremor: truth follows it exactly.
            const sgt::Angles a = sgt::attitude_by_vectors(log.acc(i), log.mag(i));
            expect_near(sgt::wrap180(a.heading_deg - truth.at(i, "heading_mag_deg")), 0.0, 2e-3, "wobble heading", i);
            expect_near(a.pitch_deg, truth.at(i, "pitch_deg"), 2e-3, "wobble pitch", i);
            if (t >= 1.0) {
                max_dev = std::max(max_dev, std::fabs(sgt::wrap180(truth.at(i, "heading_mag_deg") - 45.0)));
            }
        } else {
            // Linear acceleration: accel = gravity direction − a/g, |a| ≤ 50 mg per axis.
            const Eigen::Vector3d g(-std::sin(pitch), std::cos(pitch) * std::sin(roll),
                                    std::cos(pitch) * std::cos(roll));
            const double lin = (log.acc(i) - g).norm();
            assert_true(lin <= 0.050 * std::sqrt(3.0) + 1e-5);
            max_lin = std::max(max_lin, lin);
        }
    }
    assert_true(max_dev > 2.5 && max_dev <= 3.0 + 1e-6);
    assert_true(max_lin > 0.04);
}

// Rolling deck: roll ±8° at 0.2 Hz and pitch ±5° at 0.1 Hz over a turn, exactly the sines
// (from 0 when the directive takes effect); the vectors agree with the truth; the surge and
// sway acceleration of the second part stays within its amplitude per axis.
void deck_rolls_and_pitches(void **state)
{
    (void)state;
    sgt::generate("deck", "rate_hz 20\nfield 50 60 0\nhold 0 0 0 1\ndeck 8 0.2 5 0.1\nturn 20 6\n"
                          "deck 8 0.2 5 0.1 40\nturn 10 6\n");
    const Csv log = sgt::read_csv(sgt::out_path("deck.log.csv"));
    const Csv truth = sgt::read_csv(sgt::out_path("deck.truth.csv"));
    double max_roll = 0.0, max_pitch = 0.0, max_lin = 0.0;
    for (size_t i = 0; i < log.rows.size(); ++i) {
        const double t = truth.at(i, "t_s");
        const double pitch = truth.at(i, "pitch_deg"), roll = truth.at(i, "roll_deg");
        if (t >= 1.0 && t < 21.0) {
            const double tau = t - 1.0;
            expect_near(roll, 8.0 * std::sin(2.0 * sgt::kPi * 0.2 * tau), 1e-6, "deck roll", i);
            expect_near(pitch, 5.0 * std::sin(2.0 * sgt::kPi * 0.1 * tau), 1e-6, "deck pitch", i);
            expect_near(sgt::wrap180(truth.at(i, "heading_mag_deg") - 6.0 * tau), 0.0, 1e-6, "deck heading", i);
            const sgt::Angles a = sgt::attitude_by_vectors(log.acc(i), log.mag(i));
            expect_near(a.roll_deg, roll, 2e-3, "deck roll from vectors", i);
            expect_near(a.pitch_deg, pitch, 2e-3, "deck pitch from vectors", i);
            max_roll = std::max(max_roll, std::fabs(roll));
            max_pitch = std::max(max_pitch, std::fabs(pitch));
        } else if (t >= 21.0) {
            const Eigen::Vector3d g(-std::sin(pitch * sgt::kDeg), std::cos(pitch * sgt::kDeg) * std::sin(roll * sgt::kDeg),
                                    std::cos(pitch * sgt::kDeg) * std::cos(roll * sgt::kDeg));
            const double lin = (log.acc(i) - g).norm();
            assert_true(lin <= 0.040 * std::sqrt(2.0) + 1e-5);
            max_lin = std::max(max_lin, lin);
        }
    }
    assert_true(max_roll > 7.9 && max_roll <= 8.0 + 1e-9);
    assert_true(max_pitch > 4.9 && max_pitch <= 5.0 + 1e-9);
    assert_true(max_lin > 0.03);
}

void rotation_covers_the_sphere(void **state)
{
    (void)state;
    sgt::generate("rot", "rate_hz 5\nfield 50 60 0\nrotate 120 30\n");
    const Csv log = sgt::read_csv(sgt::out_path("rot.log.csv"));
    std::vector<Eigen::Vector3d> dirs;
    for (size_t i = 0; i < log.rows.size(); ++i) {
        dirs.push_back(log.mag(i).normalized());
    }
    // Every one of the 26 cube directions has a field sample within 30 degrees.
    for (int x = -1; x <= 1; ++x) {
        for (int y = -1; y <= 1; ++y) {
            for (int z = -1; z <= 1; ++z) {
                if (x == 0 && y == 0 && z == 0) continue;
                const Eigen::Vector3d probe = Eigen::Vector3d(x, y, z).normalized();
                double best = 180.0;
                for (const Eigen::Vector3d &d : dirs) {
                    best = std::min(best, std::acos(std::clamp(d.dot(probe), -1.0, 1.0)) / sgt::kDeg);
                }
                if (best > 30.0) {
                    fail_msg("direction (%d,%d,%d) not covered: nearest sample %.1f deg", x, y, z, best);
                }
            }
        }
    }
}

// A hand tumble (rotate with amplitudes): pitch and roll reach but do not pass ±75°.
void hand_tumble_limits_the_tilt(void **state)
{
    (void)state;
    sgt::generate("tumble", "rate_hz 10\nfield 50 60 0\nrotate 60 25 75 75\n");
    const Csv truth = sgt::read_csv(sgt::out_path("tumble.truth.csv"));
    double max_pitch = 0.0, max_roll = 0.0;
    for (size_t i = 0; i < truth.rows.size(); ++i) {
        max_pitch = std::max(max_pitch, std::fabs(truth.at(i, "pitch_deg")));
        max_roll = std::max(max_roll, std::fabs(truth.at(i, "roll_deg")));
    }
    assert_true(max_pitch > 70.0 && max_pitch <= 75.0 + 1e-6);
    assert_true(max_roll > 70.0 && max_roll <= 75.0 + 1e-6);
}

}  // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(clean_log_keeps_field_gravity_and_dip),
        cmocka_unit_test(clean_log_attitude_matches_truth),
        cmocka_unit_test(all_24_mounts_round_trip),
        cmocka_unit_test(factory_errors_invert_exactly),
        cmocka_unit_test(onsite_correction_in_header_restores_field),
        cmocka_unit_test(wobble_moves_attitude_and_adds_linear_acceleration),
        cmocka_unit_test(deck_rolls_and_pitches),
        cmocka_unit_test(rotation_covers_the_sphere),
        cmocka_unit_test(hand_tumble_limits_the_tilt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
