// output_writer.h — runs the scenario sample by sample and writes the ICD §2 sensor log,
// the truth file and the optional hold list (formats in docs/scenario-gen.md §outputs).
#ifndef SCENARIO_GEN_OUTPUT_WRITER_H
#define SCENARIO_GEN_OUTPUT_WRITER_H

#include "scenario.h"

#include <cstdio>
#include <string>

namespace scen {

struct OutputFiles {
    std::FILE *log = nullptr;     // required
    std::FILE *truth = nullptr;   // optional (nullptr = not written)
    std::FILE *holds = nullptr;   // optional
};

struct GenerateStats {
    long samples = 0;
    long clipped_samples = 0;
};

// Number of samples: t_n = t0 + n/rate for every n with n/rate < duration. O(1).
long sample_count(const Scenario &s);

// Writes all outputs. command_line goes into the log's first comment. O(samples) time,
// O(1) memory beyond the scenario. Returns false when a write failed.
bool generate_outputs(const Scenario &s, const std::string &command_line, const OutputFiles &files,
                      GenerateStats *stats);

}  // namespace scen

#endif  // SCENARIO_GEN_OUTPUT_WRITER_H
