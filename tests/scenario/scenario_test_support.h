// scenario_test_support.h — helpers for the scenario-gen tests: run the generator, read
// its CSV outputs and header comments, and an independent attitude computation.
// Everything here is written from the documented conventions (docs/scenario-gen.md),
// not from the generator's sources.
#ifndef SCENARIO_TEST_SUPPORT_H
#define SCENARIO_TEST_SUPPORT_H

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include <Eigen/Dense>
extern "C" {
#include <cmocka.h>
}

namespace sgt {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// A CSV file: header names, numeric rows, and the '#' comment lines.
struct Csv {
    std::vector<std::string> names;
    std::vector<std::vector<double>> rows;
    std::vector<std::string> comments;

    int col(const std::string &name) const
    {
        for (size_t i = 0; i < names.size(); ++i) {
            if (names[i] == name) {
                return static_cast<int>(i);
            }
        }
        fail_msg("column %s missing", name.c_str());
        return -1;
    }

    // The numbers after "# <key>" in the comment lines (e.g. "onsite_A").
    std::vector<double> header_values(const std::string &key) const
    {
        for (const std::string &c : comments) {
            std::istringstream in(c);
            std::string hash, word;
            in >> hash;
            while (in >> word) {
                if (word == key) {
                    std::vector<double> v;
                    double x;
                    while (in >> x) {
                        v.push_back(x);
                    }
                    return v;
                }
            }
        }
        fail_msg("header key %s missing", key.c_str());
        return {};
    }

    // The word after "<key>" in the comment lines.
    std::string header_word(const std::string &key) const
    {
        for (const std::string &c : comments) {
            std::istringstream in(c);
            std::string word;
            while (in >> word) {
                if (word == key && (in >> word)) {
                    return word;
                }
            }
        }
        fail_msg("header key %s missing", key.c_str());
        return "";
    }

    Eigen::Vector3d vec(size_t row, const char *x, const char *y, const char *z) const
    {
        return Eigen::Vector3d(rows[row][static_cast<size_t>(col(x))], rows[row][static_cast<size_t>(col(y))],
                               rows[row][static_cast<size_t>(col(z))]);
    }
    Eigen::Vector3d mag(size_t row) const { return vec(row, "mag_x_uT", "mag_y_uT", "mag_z_uT"); }
    Eigen::Vector3d acc(size_t row) const { return vec(row, "acc_x_g", "acc_y_g", "acc_z_g"); }
    double at(size_t row, const char *name) const { return rows[row][static_cast<size_t>(col(name))]; }
};

inline Csv read_csv(const std::string &path)
{
    Csv csv;
    std::ifstream in(path);
    if (!in) {
        fail_msg("cannot read %s", path.c_str());
    }
    std::string line;
    bool have_header = false;
    while (std::getline(in, line)) {
        if (!line.empty() && line[0] == '#') {
            csv.comments.push_back(line);
            continue;
        }
        std::vector<std::string> fields;
        std::stringstream ss(line);
        std::string f;
        while (std::getline(ss, f, ',')) {
            fields.push_back(f);
        }
        if (!have_header) {
            csv.names = fields;
            have_header = true;
            continue;
        }
        std::vector<double> row;
        for (const std::string &x : fields) {
            char *end = nullptr;
            const double v = std::strtod(x.c_str(), &end);
            if (end == x.c_str() || *end != '\0') {
                fail_msg("%s: bad number '%s'", path.c_str(), x.c_str());
            }
            row.push_back(v);
        }
        if (row.size() != csv.names.size()) {
            fail_msg("%s: row with %zu fields, header has %zu", path.c_str(), row.size(), csv.names.size());
        }
        csv.rows.push_back(row);
    }
    return csv;
}

inline std::string out_path(const std::string &name)
{
    return std::string(SCENARIO_TEST_OUT_DIR) + "/" + name;
}

inline std::string scenario_path(const std::string &name)
{
    return std::string(SCENARIO_DIR) + "/" + name;
}

// Runs scenario-gen with the given arguments (already shell-quoted where needed); stderr
// goes to <out>/<tag>.err. Returns the exit status (-1 when it did not exit normally).
inline int run_gen(const std::string &args, const std::string &tag, std::string *stderr_text = nullptr)
{
    const std::string err = out_path(tag + ".err");
    const std::string cmd = std::string("'") + SCENARIO_GEN_PATH + "' " + args + " 2>'" + err + "'";
    const int st = std::system(cmd.c_str());
    if (stderr_text != nullptr) {
        std::ifstream in(err);
        std::stringstream ss;
        ss << in.rdbuf();
        *stderr_text = ss.str();
    }
    return (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
}

// Writes text to <out>/<name> and returns the path.
inline std::string write_file(const std::string &name, const std::string &text)
{
    const std::string p = out_path(name);
    std::ofstream o(p);
    o << text;
    return p;
}

// Generates <tag>.log.csv / <tag>.truth.csv from scenario text; asserts success.
inline void generate(const std::string &tag, const std::string &scn_text, const std::string &extra_args = "")
{
    const std::string scn = write_file(tag + ".scn", scn_text);
    const int rc = run_gen("'" + scn + "' --log '" + out_path(tag + ".log.csv") + "' --truth '" +
                               out_path(tag + ".truth.csv") + "' " + extra_args,
                           tag);
    if (rc != 0) {
        fail_msg("scenario-gen failed for %s (exit %d), see %s.err", tag.c_str(), rc, tag.c_str());
    }
}

inline double wrap180(double d)
{
    double w = std::fmod(d, 360.0);
    if (w > 180.0) w -= 360.0;
    if (w <= -180.0) w += 360.0;
    return w;
}

// Carrier attitude from gravity-positive accel and field, both in the carrier frame, by
// vector geometry (not the seed's rotation formula): down = acc, east = down × field,
// north = east × down; heading = bearing of the X axis in (north, east).
struct Angles {
    double heading_deg, pitch_deg, roll_deg;
};

inline Angles attitude_by_vectors(const Eigen::Vector3d &acc, const Eigen::Vector3d &mag)
{
    const Eigen::Vector3d down = acc.normalized();
    const Eigen::Vector3d east = down.cross(mag).normalized();
    const Eigen::Vector3d north = east.cross(down);
    Angles a;
    a.heading_deg = std::atan2(east(0), north(0)) / kDeg;
    if (a.heading_deg < 0.0) a.heading_deg += 360.0;
    a.pitch_deg = std::asin(std::clamp(-down(0), -1.0, 1.0)) / kDeg;
    a.roll_deg = std::atan2(down(1), down(2)) / kDeg;
    return a;
}

inline void expect_near(double got, double want, double tol, const char *what, size_t row)
{
    if (!(std::fabs(got - want) <= tol)) {
        fail_msg("%s (row %zu): got %.9g, want %.9g (tol %g)", what, row, got, want, tol);
    }
}

}  // namespace sgt

#endif  // SCENARIO_TEST_SUPPORT_H
