// scenario.h — the parsed scenario: environment, platform, sensor errors and the attitude
// program. Plain data; the model is documented in docs/scenario-gen.md.
#ifndef SCENARIO_GEN_SCENARIO_H
#define SCENARIO_GEN_SCENARIO_H

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace scen {

// Carrier attitude, ZYX Euler angles in degrees; heading is MAGNETIC (see docs).
struct Attitude {
    double heading_deg = 0.0;
    double pitch_deg = 0.0;
    double roll_deg = 0.0;
};

// Hand-held tremor added on top of the programmed attitude (0,0,0 = off).
struct Wobble {
    double amplitude_deg = 0.0;
    double freq_hz = 0.0;
    double lin_acc_mg = 0.0;
    double t_on_s = 0.0;   // time (from t0) the wobble directive took effect: sines start at 0
    bool active() const { return amplitude_deg > 0.0 || lin_acc_mg > 0.0; }
};

// A ship's rolling deck added on top of the programmed attitude (0 amplitudes = off):
// roll and pitch sines, and a wave-driven surge/sway acceleration (NED x at 1.37 × the
// pitch frequency, y at 1.61 × the roll frequency).
struct Deck {
    double roll_amp_deg = 0.0;
    double roll_hz = 0.0;
    double pitch_amp_deg = 0.0;
    double pitch_hz = 0.0;
    double lin_acc_mg = 0.0;
    double t_on_s = 0.0;   // sines start at 0 when the directive takes effect
    bool active() const { return roll_amp_deg > 0.0 || pitch_amp_deg > 0.0 || lin_acc_mg > 0.0; }
};

// Firmware-side factory correction of one sensor, seed eqs. 4/5: v1 = T(θ)·(k⊙v0 + o).
struct FactoryAxis {
    Eigen::Vector3d gain = Eigen::Vector3d::Ones();
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();       // µT or g
    Eigen::Vector3d nonorth_deg = Eigen::Vector3d::Zero();  // θa, θb, θc
    // Temperature drift (issue 9): at dT = T − (the `temperature` base C),
    // v1 = T(θ)·(k⊙(1 + γ·dT)⊙v0 + o + δ·dT).
    Eigen::Vector3d offset_per_c = Eigen::Vector3d::Zero();  // δ, µT/°C or g/°C
    Eigen::Vector3d gain_per_c = Eigen::Vector3d::Zero();    // γ, 1/°C
};

enum class SegmentKind { Hold, Move, Turn, Rotate };

// One primitive segment of the program (sweeps are expanded into holds and moves).
struct Segment {
    SegmentKind kind = SegmentKind::Hold;
    double t_start_s = 0.0;   // from t0
    double duration_s = 0.0;
    Attitude from;            // attitude at the segment start
    Attitude to;              // hold/move target; for turn/rotate, the attitude at its end
    double rate_dps = 0.0;    // turn and rotate
    double pitch_amp_deg = 70.0;  // rotate: tumble excursions (default: all orientations)
    double roll_amp_deg = 160.0;
    Wobble wobble;
    Deck deck;
    int source_line = 0;
};

struct Scenario {
    double rate_hz = 50.0;
    double t0_s = 0.0;
    double field_ut = 50.0;
    double dip_deg = 60.0;
    double decl_deg = 0.0;
    double noise_mag_nt = 0.0;
    double noise_acc_mg = 0.0;
    double noise_temp_c = 0.0;
    int mount_index = 0;                         // mount_table.h
    Eigen::Vector3d hard_iron_ut = Eigen::Vector3d::Zero();
    Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();
    FactoryAxis mag;
    FactoryAxis acc;
    Eigen::Vector3d mag_align_deg = Eigen::Vector3d::Zero();  // mag_to_acc = Rz·Ry·Rx
    Eigen::Vector3d acc_align_deg = Eigen::Vector3d::Zero();  // acc_to_board = Rz·Ry·Rx
    double temp_c = 25.0;
    double temp_ramp_c_per_s = 0.0;
    double temp_ramp_start_s = 0.0;              // ramp starts this long after t0
    double temp_end_c = NAN;                     // the ramp stops here (NAN: never)
    double clip_mag_ut = 0.0;                    // 0 = no saturation
    double clip_acc_g = 0.0;
    uint64_t seed = 1;
    std::string source_name;                     // for the log header
    std::vector<Segment> segments;

    double duration_s() const
    {
        return segments.empty() ? 0.0 : segments.back().t_start_s + segments.back().duration_s;
    }
};

}  // namespace scen

#endif  // SCENARIO_GEN_SCENARIO_H
