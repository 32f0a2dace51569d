// scenario_parser.cpp — see scenario_parser.h. Errors are thrown internally as ParseFail
// and turned into the "<where>: <what>" message at the top.
#include "scenario_parser.h"

#include "attitude_program.h"
#include "mount_table.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

namespace scen {
namespace {

struct Directive {
    std::string where;   // "file:12", "--line 2" or "--set field"
    std::string key;
    std::vector<std::string> args;
};

struct ParseFail {
    std::string message;
};

[[noreturn]] void fail(const Directive &d, const std::string &what)
{
    throw ParseFail{d.where + ": " + what};
}

std::vector<std::string> split_words(const std::string &text)
{
    std::istringstream in(text);
    std::vector<std::string> words;
    std::string w;
    while (in >> w) {
        words.push_back(w);
    }
    return words;
}

// Settings may appear once; --set can replace them. Segment directives cannot be --set.
const std::set<std::string> kSettingKeys = {"rate_hz", "t0", "field", "noise", "mount", "hard_iron",
                                            "soft_iron", "mag_factory", "acc_factory",
                                            "temperature", "seed", "clip"};
const std::set<std::string> kSegmentKeys = {"hold", "move", "sweep", "turn", "rotate", "wobble", "deck"};

double number(const Directive &d, size_t i, const char *what)
{
    if (i >= d.args.size()) {
        fail(d, std::string("missing ") + what);
    }
    const std::string &tok = d.args[i];
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
        fail(d, std::string("bad number '") + tok + "' for " + what);
    }
    return v;
}

void expect_count(const Directive &d, size_t n, const char *usage)
{
    if (d.args.size() != n) {
        fail(d, "'" + d.key + "' takes " + std::to_string(n) + " values: " + d.key + " " + usage);
    }
}

Eigen::Vector3d vector3(const Directive &d, size_t i, const char *what)
{
    return Eigen::Vector3d(number(d, i, what), number(d, i + 1, what), number(d, i + 2, what));
}

void require(const Directive &d, bool ok, const std::string &what)
{
    if (!ok) {
        fail(d, what);
    }
}

// "gain k k k offset o o o nonorth_deg a b c [align_deg x y z] [offset_per_C d d d]
// [gain_per_C g g g]", groups in any order.
void parse_factory(const Directive &d, FactoryAxis *axis, Eigen::Vector3d *align_deg)
{
    size_t i = 0;
    while (i < d.args.size()) {
        const std::string &group = d.args[i];
        if (i + 4 > d.args.size()) {
            fail(d, "'" + group + "' needs 3 values");
        }
        const Eigen::Vector3d v = vector3(d, i + 1, group.c_str());
        if (group == "gain") {
            require(d, v.minCoeff() > 0.0, "gains must be positive");
            axis->gain = v;
        } else if (group == "offset") {
            axis->offset = v;
        } else if (group == "nonorth_deg") {
            require(d, v.cwiseAbs().maxCoeff() < 45.0, "non-orthogonality angles must be below 45 deg");
            axis->nonorth_deg = v;
        } else if (group == "align_deg") {
            require(d, v.cwiseAbs().maxCoeff() < 45.0, "alignment angles must be below 45 deg");
            *align_deg = v;
        } else if (group == "offset_per_C") {
            axis->offset_per_c = v;
        } else if (group == "gain_per_C") {
            require(d, v.cwiseAbs().maxCoeff() < 0.01, "gain drift must be below 0.01 per deg C");
            axis->gain_per_c = v;
        } else {
            fail(d, "unknown group '" + group + "' (gain, offset, nonorth_deg, align_deg, offset_per_C, gain_per_C)");
        }
        i += 4;
    }
}

void apply_setting(const Directive &d, Scenario *s)
{
    const std::string &k = d.key;
    if (k == "rate_hz") {
        expect_count(d, 1, "<hz>");
        s->rate_hz = number(d, 0, "rate");
        require(d, s->rate_hz > 0.0 && s->rate_hz <= 10000.0, "rate must be in (0, 10000] Hz");
    } else if (k == "t0") {
        expect_count(d, 1, "<seconds>");
        s->t0_s = number(d, 0, "start time");
    } else if (k == "field") {
        expect_count(d, 3, "<F_uT> <dip_deg> <decl_deg>");
        s->field_ut = number(d, 0, "field");
        s->dip_deg = number(d, 1, "dip");
        s->decl_deg = number(d, 2, "declination");
        require(d, s->field_ut > 0.0, "field must be positive");
        require(d, std::fabs(s->dip_deg) <= 90.0, "dip must be in [-90, 90] deg");
        require(d, std::fabs(s->decl_deg) <= 180.0, "declination must be in [-180, 180] deg");
    } else if (k == "noise") {
        expect_count(d, 3, "<mag_nT> <acc_mg> <temp_C>");
        s->noise_mag_nt = number(d, 0, "mag noise");
        s->noise_acc_mg = number(d, 1, "accel noise");
        s->noise_temp_c = number(d, 2, "temperature noise");
        require(d, s->noise_mag_nt >= 0.0 && s->noise_acc_mg >= 0.0 && s->noise_temp_c >= 0.0,
                "noise levels must be >= 0");
    } else if (k == "mount") {
        if (d.args.size() == 1) {
            const double idx = number(d, 0, "mount index");
            require(d, idx >= 0.0 && idx < kMountCount && idx == std::floor(idx), "mount index must be 0..23");
            s->mount_index = static_cast<int>(idx);
        } else {
            expect_count(d, 2, "<sx> <sy> (e.g. +X +Y) or mount <index 0..23>");
            const int sx = mount_axis_code(d.args[0]);
            const int sy = mount_axis_code(d.args[1]);
            require(d, sx >= 0 && sy >= 0, "mount axes are +X -X +Y -Y +Z -Z");
            s->mount_index = mount_index_of(sx, sy);
            require(d, s->mount_index >= 0, "mount axes must be perpendicular");
        }
    } else if (k == "hard_iron") {
        expect_count(d, 3, "<hx_uT> <hy_uT> <hz_uT>");
        s->hard_iron_ut = vector3(d, 0, "hard iron");
    } else if (k == "soft_iron") {
        expect_count(d, 9, "<s11> <s12> <s13> <s21> ... <s33> (row-major)");
        for (int i = 0; i < 9; ++i) {
            s->soft_iron(i / 3, i % 3) = number(d, static_cast<size_t>(i), "soft iron");
        }
        const Eigen::JacobiSVD<Eigen::Matrix3d> svd(s->soft_iron);
        const Eigen::Vector3d sv = svd.singularValues();
        require(d, s->soft_iron.determinant() > 0.0 && sv(2) > 1e-3 * sv(0),
                "soft iron must be well conditioned with a positive determinant");
    } else if (k == "mag_factory") {
        parse_factory(d, &s->mag, &s->mag_align_deg);
    } else if (k == "acc_factory") {
        parse_factory(d, &s->acc, &s->acc_align_deg);
    } else if (k == "temperature") {
        require(d, d.args.size() >= 1 && d.args.size() <= 4,
                "'temperature' takes 1 to 4 values: temperature <C> [<ramp_C_per_s> [<start_s> [<end_C>]]]");
        s->temp_c = number(d, 0, "temperature");
        s->temp_ramp_c_per_s = d.args.size() >= 2 ? number(d, 1, "temperature ramp") : 0.0;
        s->temp_ramp_start_s = d.args.size() >= 3 ? number(d, 2, "temperature ramp start") : 0.0;
        s->temp_end_c = d.args.size() >= 4 ? number(d, 3, "temperature ramp end") : NAN;
        require(d, s->temp_ramp_start_s >= 0.0, "the ramp start must not be negative");
    } else if (k == "seed") {
        expect_count(d, 1, "<non-negative integer>");
        const double v = number(d, 0, "seed");
        require(d, v >= 0.0 && v == std::floor(v) && v < 9007199254740992.0, "seed must be a non-negative integer");
        s->seed = static_cast<uint64_t>(v);
    } else if (k == "clip") {
        expect_count(d, 2, "<mag_uT> <acc_g>  (0 = no clipping)");
        s->clip_mag_ut = number(d, 0, "mag clip");
        s->clip_acc_g = number(d, 1, "accel clip");
        require(d, s->clip_mag_ut >= 0.0 && s->clip_acc_g >= 0.0, "clip ranges must be >= 0");
    }
}

// Builds the primitive segment list from the program directives.
class ProgramBuilder {
public:
    explicit ProgramBuilder(Scenario *s) : s_(s) {}

    void apply(const Directive &d)
    {
        if (d.key == "hold" || d.key == "move") {
            expect_count(d, 4, "<heading> <pitch> <roll> <seconds>");
            const Attitude a = attitude(d, 0);
            const double secs = duration(d, 3);
            add(d.key == "hold" ? SegmentKind::Hold : SegmentKind::Move, a, secs, d);
        } else if (d.key == "sweep") {
            expect_count(d, 7, "<h0> <h1> <step> <pitch> <roll> <hold_s> <move_s>");
            sweep(d);
        } else if (d.key == "turn") {
            expect_count(d, 2, "<seconds> <rate_dps>");
            const double secs = duration(d, 0);
            const double rate = number(d, 1, "rate");
            require(d, rate != 0.0, "turn rate must not be 0");
            Attitude end = current_;
            end.heading_deg += rate * secs;
            Segment seg = make(SegmentKind::Turn, normalize_attitude(end), secs, d);
            seg.rate_dps = rate;
            push(seg);
        } else if (d.key == "rotate") {
            require(d, d.args.size() == 2 || d.args.size() == 4,
                    "expected <seconds> <rate_dps> [<pitch_amp_deg> <roll_amp_deg>]");
            const double secs = duration(d, 0);
            const double rate = number(d, 1, "rate");
            require(d, rate != 0.0, "rotation rate must not be 0");
            Segment seg = make(SegmentKind::Rotate, current_, secs, d);
            seg.rate_dps = rate;
            if (d.args.size() == 4) {
                // A hand tumble: tilts limited to what a wrist does (e.g. ±75°).
                seg.pitch_amp_deg = number(d, 2, "pitch amplitude");
                seg.roll_amp_deg = number(d, 3, "roll amplitude");
                require(d, seg.pitch_amp_deg >= 0.0 && seg.pitch_amp_deg <= 90.0,
                        "pitch amplitude must be in [0, 90] deg");
                require(d, seg.roll_amp_deg >= 0.0 && seg.roll_amp_deg <= 180.0,
                        "roll amplitude must be in [0, 180] deg");
            }
            seg.to = normalize_attitude(
                rotate_attitude(current_, rate, secs, secs, seg.pitch_amp_deg, seg.roll_amp_deg));
            push(seg);
        } else if (d.key == "wobble") {
            expect_count(d, 3, "<amplitude_deg> <freq_hz> <lin_acc_mg>  (0 0 0 = off)");
            Wobble w;
            w.amplitude_deg = number(d, 0, "wobble amplitude");
            w.freq_hz = number(d, 1, "wobble frequency");
            w.lin_acc_mg = number(d, 2, "wobble linear acceleration");
            require(d, w.amplitude_deg >= 0.0 && w.amplitude_deg <= 30.0, "wobble amplitude must be in [0, 30] deg");
            require(d, w.lin_acc_mg >= 0.0 && w.freq_hz >= 0.0, "wobble frequency and acceleration must be >= 0");
            require(d, !w.active() || w.freq_hz > 0.0, "an active wobble needs a frequency > 0");
            w.t_on_s = t_;
            wobble_ = w;
        } else if (d.key == "deck") {
            if (d.args.size() != 5) {
                expect_count(d, 4, "<roll_amp_deg> <roll_hz> <pitch_amp_deg> <pitch_hz> [lin_acc_mg]  (0 0 0 0 = off)");
            }
            Deck k;
            k.roll_amp_deg = number(d, 0, "deck roll amplitude");
            k.roll_hz = number(d, 1, "deck roll frequency");
            k.pitch_amp_deg = number(d, 2, "deck pitch amplitude");
            k.pitch_hz = number(d, 3, "deck pitch frequency");
            k.lin_acc_mg = (d.args.size() == 5) ? number(d, 4, "deck linear acceleration") : 0.0;
            require(d, k.roll_amp_deg >= 0.0 && k.roll_amp_deg <= 45.0 && k.pitch_amp_deg >= 0.0 &&
                           k.pitch_amp_deg <= 45.0,
                    "deck amplitudes must be in [0, 45] deg");
            require(d, k.roll_hz >= 0.0 && k.pitch_hz >= 0.0 && k.lin_acc_mg >= 0.0,
                    "deck frequencies and acceleration must be >= 0");
            require(d, (k.roll_amp_deg == 0.0 && k.lin_acc_mg == 0.0) || k.roll_hz > 0.0,
                    "an active deck roll needs a frequency > 0");
            require(d, (k.pitch_amp_deg == 0.0 && k.lin_acc_mg == 0.0) || k.pitch_hz > 0.0,
                    "an active deck pitch needs a frequency > 0");
            k.t_on_s = t_;
            deck_ = k;
        }
    }

private:
    Attitude attitude(const Directive &d, size_t i)
    {
        Attitude a;
        a.heading_deg = number(d, i, "heading");
        a.pitch_deg = number(d, i + 1, "pitch");
        a.roll_deg = number(d, i + 2, "roll");
        require(d, std::fabs(a.pitch_deg) <= 90.0, "pitch must be in [-90, 90] deg");
        return normalize_attitude(a);
    }

    double duration(const Directive &d, size_t i)
    {
        const double v = number(d, i, "seconds");
        require(d, v > 0.0, "duration must be > 0 s");
        return v;
    }

    Segment make(SegmentKind kind, const Attitude &to, double secs, const Directive &d) const
    {
        Segment seg;
        seg.kind = kind;
        seg.t_start_s = t_;
        seg.duration_s = secs;
        seg.from = current_;
        seg.to = to;
        seg.wobble = wobble_;
        seg.deck = deck_;
        seg.source_line = line_number(d);
        return seg;
    }

    void add(SegmentKind kind, const Attitude &to, double secs, const Directive &d)
    {
        push(make(kind, to, secs, d));
    }

    void push(const Segment &seg)
    {
        s_->segments.push_back(seg);
        t_ += seg.duration_s;
        current_ = seg.to;
    }

    void sweep(const Directive &d)
    {
        const double h0 = number(d, 0, "h0");
        const double h1 = number(d, 1, "h1");
        const double step = number(d, 2, "step");
        const double pitch = number(d, 3, "pitch");
        const double roll = number(d, 4, "roll");
        const double hold_s = duration(d, 5);
        const double move_s = duration(d, 6);
        require(d, step != 0.0 && std::fabs(step) < 180.0, "step must be non-zero and below 180 deg");
        require(d, std::fabs(pitch) <= 90.0, "pitch must be in [-90, 90] deg");
        const double steps = (h1 - h0) / step;
        require(d, steps > -1e-9 && std::fabs(steps - std::round(steps)) < 1e-6 && steps < 10000.0,
                "(h1 - h0) / step must be a non-negative whole number");
        const int n = static_cast<int>(std::lround(steps));
        for (int k = 0; k <= n; ++k) {
            Attitude a;
            a.heading_deg = h0 + k * step;
            a.pitch_deg = pitch;
            a.roll_deg = roll;
            a = normalize_attitude(a);
            // Reach the first stop smoothly unless already there (or at the very start of
            // the program), then move between stops.
            if (k > 0 || (!s_->segments.empty() && !same(a, current_))) {
                add(SegmentKind::Move, a, move_s, d);
            }
            add(SegmentKind::Hold, a, hold_s, d);
        }
    }

    static bool same(const Attitude &a, const Attitude &b)
    {
        return std::fabs(wrap_180(a.heading_deg - b.heading_deg)) < 1e-9 &&
               std::fabs(a.pitch_deg - b.pitch_deg) < 1e-9 && std::fabs(wrap_180(a.roll_deg - b.roll_deg)) < 1e-9;
    }

    static int line_number(const Directive &d)
    {
        const size_t colon = d.where.rfind(':');
        return colon == std::string::npos ? 0 : std::atoi(d.where.c_str() + colon + 1);
    }

    Scenario *s_;
    double t_ = 0.0;
    Attitude current_;   // the carrier starts level, facing magnetic north
    Wobble wobble_;
    Deck deck_;
};

std::vector<Directive> read_directives(const std::string &source_name, const std::vector<std::string> &lines,
                                       const std::vector<std::string> &extra_lines)
{
    std::vector<Directive> out;
    auto add_line = [&out](const std::string &where, std::string text) {
        const size_t hash = text.find('#');
        if (hash != std::string::npos) {
            text.erase(hash);
        }
        std::vector<std::string> words = split_words(text);
        if (words.empty()) {
            return;
        }
        Directive d;
        d.where = where;
        d.key = words[0];
        d.args.assign(words.begin() + 1, words.end());
        if (kSettingKeys.count(d.key) == 0 && kSegmentKeys.count(d.key) == 0) {
            fail(d, "unknown directive '" + d.key + "'");
        }
        out.push_back(d);
    };
    for (size_t i = 0; i < lines.size(); ++i) {
        add_line(source_name + ":" + std::to_string(i + 1), lines[i]);
    }
    for (size_t i = 0; i < extra_lines.size(); ++i) {
        add_line("--line " + std::to_string(i + 1), extra_lines[i]);
    }
    return out;
}

void apply_overrides(const std::vector<std::string> &overrides, std::vector<Directive> *dirs)
{
    for (const std::string &ov : overrides) {
        const size_t eq = ov.find('=');
        Directive d;
        d.key = ov.substr(0, eq);
        d.where = "--set " + d.key;
        if (eq == std::string::npos || eq == 0) {
            fail(d, "expected key=value[,value...]");
        }
        std::string value = ov.substr(eq + 1);
        for (char &c : value) {
            if (c == ',') {
                c = ' ';
            }
        }
        d.args = split_words(value);
        if (kSettingKeys.count(d.key) == 0) {
            fail(d, "not a setting (settings: rate_hz t0 field noise mount hard_iron soft_iron "
                    "mag_factory acc_factory temperature seed clip)");
        }
        bool replaced = false;
        for (Directive &existing : *dirs) {
            if (existing.key == d.key) {
                existing = d;
                replaced = true;
            }
        }
        if (!replaced) {
            dirs->insert(dirs->begin(), d);
        }
    }
}

}  // namespace

bool parse_scenario(const std::string &source_name, const std::vector<std::string> &lines,
                    const std::vector<std::string> &extra_lines,
                    const std::vector<std::string> &overrides, Scenario *out, std::string *error)
{
    try {
        std::vector<Directive> dirs = read_directives(source_name, lines, extra_lines);
        std::map<std::string, std::string> seen;
        for (const Directive &d : dirs) {
            if (kSettingKeys.count(d.key) != 0) {
                if (seen.count(d.key) != 0) {
                    fail(d, "'" + d.key + "' given twice (first at " + seen[d.key] + ")");
                }
                seen[d.key] = d.where;
            }
        }
        apply_overrides(overrides, &dirs);

        Scenario s;
        s.source_name = source_name;
        ProgramBuilder program(&s);
        for (const Directive &d : dirs) {
            if (kSettingKeys.count(d.key) != 0) {
                apply_setting(d, &s);
            } else {
                program.apply(d);
            }
        }
        if (s.segments.empty()) {
            throw ParseFail{source_name + ": no attitude program (hold, move, sweep, turn or rotate)"};
        }
        *out = s;
        return true;
    } catch (const ParseFail &e) {
        *error = e.message;
        return false;
    }
}

}  // namespace scen
