// `purkinje soak --minutes M`: the main job (Simbody arm, cerebellum, circle) for M minutes of
// wall time with a perturbation and a swap cycle repeating, checkpoints on, and the process's
// resident memory sampled between trials into soak.csv. Ends with a report (soak_report.json):
// RSS first / last / max and its slope, overruns, faults, swaps and trials. Memory sized once
// at configure time shows as a flat RSS after the first trials.
#pragma once

#include <cstdint>
#include <string>

namespace purkinje::app {

struct SoakOptions {
  double minutes = 60.0;
  std::string out_dir;    // empty: runs/soak-<timestamp>
  std::string task_file;  // empty: config/tasks/circle.yaml
  bool realtime = false;  // wall-clock 500 Hz (overruns mean something) instead of lockstep
};

// One cycle of the soak's schedule, in trials (2 s each on the circle): payload, elastic band
// and push, each for a few trials, then the position baseline in charge for a few, then the
// cerebellum again.
inline constexpr std::uint64_t kSoakCycleTrials = 40;

int soak(const SoakOptions& options);

// Least-squares slope of y over x; 0 for fewer than two distinct x.
double least_squares_slope(const double* x, const double* y, std::size_t n);

}  // namespace purkinje::app
