// attitude_program.cpp — see attitude_program.h.
#include "attitude_program.h"

#include <algorithm>
#include <cmath>

namespace scen {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Rotation tumbling: pitch and roll excursions and their frequencies relative to the
// heading revolution rate. Irrational ratios so the attitude never repeats and the field
// direction in the sensor frame sweeps the whole sphere.
constexpr double kTumblePitchRatio = 0.6180339887;  // golden ratio − 1
constexpr double kTumbleRollRatio = 0.4142135624;   // √2 − 1
constexpr double kTumbleRampMaxS = 2.0;

// Cosine easing: 0 -> 0, 1 -> 1, zero slope at both ends.
double ease(double u)
{
    u = std::clamp(u, 0.0, 1.0);
    return 0.5 * (1.0 - std::cos(kPi * u));
}

Attitude move_attitude(const Segment &seg, double tau_s)
{
    const double e = ease(tau_s / seg.duration_s);
    Attitude a;
    a.heading_deg = seg.from.heading_deg + e * wrap_180(seg.to.heading_deg - seg.from.heading_deg);
    a.pitch_deg = seg.from.pitch_deg + e * (seg.to.pitch_deg - seg.from.pitch_deg);
    a.roll_deg = seg.from.roll_deg + e * wrap_180(seg.to.roll_deg - seg.from.roll_deg);
    return a;
}

// Tremor: three incommensurate sines per quantity, all zero when the wobble starts.
void apply_wobble(const Wobble &w, double t_s, Attitude &a, Eigen::Vector3d &lin_acc_mg)
{
    const double tau = t_s - w.t_on_s;
    const double om = 2.0 * kPi * w.freq_hz;
    a.heading_deg += w.amplitude_deg * std::sin(om * 1.00 * tau);
    a.pitch_deg += w.amplitude_deg * std::sin(om * 1.37 * tau);
    a.roll_deg += w.amplitude_deg * std::sin(om * 0.71 * tau);
    lin_acc_mg = w.lin_acc_mg * Eigen::Vector3d(std::sin(om * 1.13 * tau), std::sin(om * 0.89 * tau),
                                                std::sin(om * 1.51 * tau));
}

// Rolling deck: roll and pitch sines, surge/sway acceleration, all zero when it starts.
void apply_deck(const Deck &k, double t_s, Attitude &a, Eigen::Vector3d &lin_acc_mg)
{
    const double tau = t_s - k.t_on_s;
    const double om_r = 2.0 * kPi * k.roll_hz, om_p = 2.0 * kPi * k.pitch_hz;
    a.roll_deg += k.roll_amp_deg * std::sin(om_r * tau);
    a.pitch_deg += k.pitch_amp_deg * std::sin(om_p * tau);
    // Wave-driven surge and sway: not in step with the roll and pitch.
    lin_acc_mg += k.lin_acc_mg * Eigen::Vector3d(std::sin(1.37 * om_p * tau), std::sin(1.61 * om_r * tau), 0.0);
}

}  // namespace

double wrap_360(double deg)
{
    double w = std::fmod(deg, 360.0);
    if (w < 0.0) {
        w += 360.0;
    }
    return (w >= 360.0) ? 0.0 : w;  // fmod of tiny negatives can round up to 360
}

double wrap_180(double deg)
{
    double w = wrap_360(deg);
    return (w > 180.0) ? w - 360.0 : w;
}

Attitude normalize_attitude(Attitude a)
{
    double p = wrap_180(a.pitch_deg);
    if (p > 90.0 || p < -90.0) {
        p = (p > 0.0 ? 180.0 : -180.0) - p;
        a.heading_deg += 180.0;
        a.roll_deg += 180.0;
    }
    a.pitch_deg = p;
    a.heading_deg = wrap_360(a.heading_deg);
    a.roll_deg = wrap_180(a.roll_deg);
    return a;
}

Eigen::Matrix3d carrier_to_ned(double heading_deg, double pitch_deg, double roll_deg)
{
    const Eigen::Matrix3d rz = Eigen::AngleAxisd(heading_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d ry = Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d rx = Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
    return rz * ry * rx;
}

Attitude rotate_attitude(const Attitude &from, double rate_dps, double duration_s, double tau_s,
                         double pitch_amp_deg, double roll_amp_deg)
{
    const double f_rev_hz = std::fabs(rate_dps) / 360.0;
    const double ramp_s = std::min(kTumbleRampMaxS, 0.25 * duration_s);
    const double e = ease(tau_s / ramp_s);  // excursions fade in: continuous at the start
    Attitude a;
    a.heading_deg = from.heading_deg + rate_dps * tau_s;
    a.pitch_deg = (1.0 - e) * from.pitch_deg +
                  e * pitch_amp_deg * std::sin(2.0 * kPi * f_rev_hz * kTumblePitchRatio * tau_s);
    a.roll_deg = from.roll_deg + e * roll_amp_deg * std::sin(2.0 * kPi * f_rev_hz * kTumbleRollRatio * tau_s);
    return a;
}

ProgramSample evaluate_program(const Scenario &s, double t_s, int segment_hint)
{
    ProgramSample out;
    if (s.segments.empty()) {
        return out;
    }
    const int n = static_cast<int>(s.segments.size());
    int i = std::clamp(segment_hint, 0, n - 1);
    // Segment starts are sums of durations and carry rounding: a sample within 1 ns of a
    // boundary belongs to the later segment.
    constexpr double kBoundaryS = 1e-9;
    while (i > 0 && t_s < s.segments[static_cast<size_t>(i)].t_start_s - kBoundaryS) {
        --i;
    }
    while (i + 1 < n && t_s >= s.segments[static_cast<size_t>(i + 1)].t_start_s - kBoundaryS) {
        ++i;
    }
    const Segment &seg = s.segments[static_cast<size_t>(i)];
    const double tau = std::clamp(t_s - seg.t_start_s, 0.0, seg.duration_s);
    Attitude a;
    switch (seg.kind) {
    case SegmentKind::Hold:
        a = seg.to;
        break;
    case SegmentKind::Move:
        a = move_attitude(seg, tau);
        break;
    case SegmentKind::Turn:
        a = seg.from;
        a.heading_deg += seg.rate_dps * tau;
        break;
    case SegmentKind::Rotate:
        a = rotate_attitude(seg.from, seg.rate_dps, seg.duration_s, tau, seg.pitch_amp_deg, seg.roll_amp_deg);
        break;
    }
    if (seg.wobble.active()) {
        apply_wobble(seg.wobble, t_s, a, out.lin_acc_ned_mg);
    }
    if (seg.deck.active()) {
        apply_deck(seg.deck, t_s, a, out.lin_acc_ned_mg);
    }
    out.attitude = normalize_attitude(a);
    out.is_static = (seg.kind == SegmentKind::Hold);
    out.segment = i;
    return out;
}

}  // namespace scen
