// scenario_parser.h — the .scn scenario language (docs/scenario-gen.md §scenario files).
#ifndef SCENARIO_GEN_SCENARIO_PARSER_H
#define SCENARIO_GEN_SCENARIO_PARSER_H

#include "scenario.h"

#include <string>
#include <vector>

namespace scen {

// Parses the lines of a scenario (line i of `lines` is line i+1 of source_name), then
// `extra_lines` (as if appended, named "--line N"), with each "key=v1,v2,..." of
// `overrides` replacing the arguments of setting `key` (or adding it when absent).
// Returns true and fills *out; on the first error returns false and sets *error to
// "<source>:<line>: <what>" (or "--set <key>: <what>"). O(lines + samples of sweeps).
bool parse_scenario(const std::string &source_name, const std::vector<std::string> &lines,
                    const std::vector<std::string> &extra_lines,
                    const std::vector<std::string> &overrides, Scenario *out, std::string *error);

}  // namespace scen

#endif  // SCENARIO_GEN_SCENARIO_PARSER_H
