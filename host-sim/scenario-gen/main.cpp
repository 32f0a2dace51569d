// main.cpp — scenario-gen command line (docs/scenario-gen.md §command line).
#include "output_writer.h"
#include "scenario_parser.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

const char kUsage[] =
    "usage: scenario-gen [SCENARIO.scn] --log OUT.log.csv [--truth OUT.truth.csv]\n"
    "                    [--holds OUT.holds.csv] [--seed N] [--set key=v1,v2,...]...\n"
    "                    [--line \"directive ...\"]...\n"
    "  Writes an ICD section 2 sensor log (and ground truth) from a physical model.\n"
    "  --set replaces a setting of the scenario (e.g. --set field=22,75,3);\n"
    "  --line appends a directive (a scenario can be given entirely with --line).\n"
    "  '-' as an output path means stdout. See docs/scenario-gen.md.\n";

struct Options {
    std::string scenario_path;
    std::string log_path;
    std::string truth_path;
    std::string holds_path;
    std::string seed;
    std::vector<std::string> overrides;
    std::vector<std::string> extra_lines;
};

int usage_error(const std::string &what)
{
    std::fprintf(stderr, "scenario-gen: %s\n%s", what.c_str(), kUsage);
    return 2;
}

bool read_lines(const std::string &path, std::vector<std::string> *lines)
{
    std::ifstream in(path);
    if (!in) {
        return false;
    }
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') {
            line.pop_back();
        }
        lines->push_back(line);
    }
    return !in.bad();
}

std::FILE *open_output(const std::string &path)
{
    if (path.empty()) {
        return nullptr;
    }
    return path == "-" ? stdout : std::fopen(path.c_str(), "w");
}

bool close_output(std::FILE *f)
{
    if (f == nullptr) {
        return true;
    }
    return f == stdout ? std::fflush(f) == 0 : std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char **argv)
{
    Options opt;
    std::string command_line = "scenario-gen";
    for (int i = 1; i < argc; ++i) {
        command_line += std::string(" ") + argv[i];
        const std::string a = argv[i];
        auto value = [&](std::string *dst) {
            if (i + 1 >= argc) {
                return false;
            }
            *dst = argv[++i];
            command_line += std::string(" ") + *dst;
            return true;
        };
        std::string v;
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a == "--log") {
            if (!value(&opt.log_path)) return usage_error("--log needs a path");
        } else if (a == "--truth") {
            if (!value(&opt.truth_path)) return usage_error("--truth needs a path");
        } else if (a == "--holds") {
            if (!value(&opt.holds_path)) return usage_error("--holds needs a path");
        } else if (a == "--seed") {
            if (!value(&opt.seed)) return usage_error("--seed needs a value");
        } else if (a == "--set") {
            if (!value(&v)) return usage_error("--set needs key=value");
            opt.overrides.push_back(v);
        } else if (a == "--line") {
            if (!value(&v)) return usage_error("--line needs a directive");
            opt.extra_lines.push_back(v);
        } else if (a.size() > 1 && a[0] == '-') {
            return usage_error("unknown option " + a);
        } else if (opt.scenario_path.empty()) {
            opt.scenario_path = a;
        } else {
            return usage_error("more than one scenario file");
        }
    }
    if (opt.log_path.empty()) {
        return usage_error("--log is required");
    }
    if (opt.scenario_path.empty() && opt.extra_lines.empty()) {
        return usage_error("give a scenario file or --line directives");
    }
    if (!opt.seed.empty()) {
        opt.overrides.push_back("seed=" + opt.seed);
    }

    std::vector<std::string> lines;
    if (!opt.scenario_path.empty() && !read_lines(opt.scenario_path, &lines)) {
        std::fprintf(stderr, "scenario-gen: cannot read %s\n", opt.scenario_path.c_str());
        return 1;
    }
    scen::Scenario scenario;
    std::string error;
    const std::string name = opt.scenario_path.empty() ? "(command line)" : opt.scenario_path;
    if (!scen::parse_scenario(name, lines, opt.extra_lines, opt.overrides, &scenario, &error)) {
        std::fprintf(stderr, "scenario-gen: %s\n", error.c_str());
        return 1;
    }

    scen::OutputFiles files;
    files.log = open_output(opt.log_path);
    files.truth = open_output(opt.truth_path);
    files.holds = open_output(opt.holds_path);
    if (files.log == nullptr || (!opt.truth_path.empty() && files.truth == nullptr) ||
        (!opt.holds_path.empty() && files.holds == nullptr)) {
        std::fprintf(stderr, "scenario-gen: cannot open an output file: %s\n", std::strerror(errno));
        return 1;
    }
    scen::GenerateStats stats;
    bool ok = scen::generate_outputs(scenario, command_line, files, &stats);
    ok = close_output(files.log) && ok;
    ok = close_output(files.truth) && ok;
    ok = close_output(files.holds) && ok;
    if (!ok) {
        std::fprintf(stderr, "scenario-gen: write error\n");
        return 1;
    }
    if (stats.clipped_samples > 0) {
        std::fprintf(stderr, "scenario-gen: %ld of %ld samples saturated (clip)\n", stats.clipped_samples,
                     stats.samples);
    }
    return 0;
}
