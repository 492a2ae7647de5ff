// RESULTS.md of `experiment paper`: the paper's Tables III and IV beside ours, the figures,
// Fig. 7's sequence, the interaction forces, the unseen trajectory and the sensitivity table,
// every number computed here from the stages' own CSV files. Off-RT.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "experiment/plan.hpp"
#include "experiment/runner.hpp"
#include "experiment/stage_csv.hpp"

namespace purkinje::app {

struct ReportRun {
  std::string command;   // as typed, for the record
  double wall_s = 0.0;   // the whole experiment
};

// What every experiment's report shares: "mean ± sd" (4 decimals; n/a without rows), a number
// printed with `f`, the stages' table (trials done, wall time, status) and the warnings' list
// (a failed stage's reason added to `warnings`).
std::string fmt(const MeanSd& m);
std::string fmt1(double x, const char* f = "%.1f");
void write_stages(std::ostream& md, const Plan& plan, const std::vector<StageOutcome>& outcomes,
                  const std::string& out_dir);
void write_warnings(std::ostream& md, const std::vector<StageOutcome>& outcomes, std::vector<std::string>& warnings);

// Writes <out>/RESULTS.md and <out>/results/*.png (paths relative to <out>, so the pair can be
// copied to docs/). Returns the warnings (missing data, gnuplot failures).
std::vector<std::string> write_report(const Plan& plan, const std::vector<StageOutcome>& outcomes,
                                      const std::string& out_dir, const ReportRun& run);

}  // namespace purkinje::app
