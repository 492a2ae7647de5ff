// The report of `experiment sweep`: per point, the final-window MAE (the mean of its last
// trials) as mean and sd over the seeds, in SWEEP.md and sweep.csv, and one gnuplot figure per
// varied parameter (results/<key>.png), every number from the stages' own trials.csv. Off-RT.
#pragma once

#include <string>
#include <vector>

#include "experiment/runner.hpp"
#include "experiment/sweep_plan.hpp"

namespace purkinje::app {

// Returns the warnings (a stage without results, gnuplot missing or failing).
std::vector<std::string> write_sweep_report(const SweepPlan& sweep, const std::vector<StageOutcome>& outcomes,
                                            const std::string& out_dir, const std::string& command, double wall_s);

}  // namespace purkinje::app
