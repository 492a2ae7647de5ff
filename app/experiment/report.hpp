// RESULTS.md of `experiment paper`: the paper's Tables III and IV beside ours, the figures,
// Fig. 7's sequence, the interaction forces, the unseen trajectory and the sensitivity table,
// every number computed here from the stages' own CSV files. Off-RT.
#pragma once

#include <string>
#include <vector>

#include "experiment/plan.hpp"
#include "experiment/runner.hpp"

namespace purkinje::app {

struct ReportRun {
  std::string command;   // as typed, for the record
  double wall_s = 0.0;   // the whole experiment
};

// Writes <out>/RESULTS.md and <out>/results/*.png (paths relative to <out>, so the pair can be
// copied to docs/). Returns the warnings (missing data, gnuplot failures).
std::vector<std::string> write_report(const Plan& plan, const std::vector<StageOutcome>& outcomes,
                                      const std::string& out_dir, const ReportRun& run);

}  // namespace purkinje::app
