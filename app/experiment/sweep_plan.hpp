// A sweep as stages: one per point and seed, each a folder with its generated task file (and
// arm file, when an `arm.` key varies), checked as `purkinje run` will read them before any
// stage starts. Off-RT.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "experiment/plan.hpp"
#include "experiment/sweep_file.hpp"

namespace purkinje::app {

struct SweepPoint {
  std::vector<std::size_t> value_of;  // per parameter, the index of its value
};

struct SweepPlan {
  SweepFile sweep;
  std::vector<SweepPoint> points;
  std::vector<std::uint64_t> seeds;  // the sweep's, or the task's own
  Plan plan;                         // stage point * seeds.size() + seed index
  // What one stage's run makes resident, measured at the check: this program's own size and
  // the largest a point's controller grew it by when configured (0: no simulator to check on).
  std::uint64_t stage_memory_bytes = 0;
  std::size_t stage_of(std::size_t point, std::size_t seed) const { return point * seeds.size() + seed; }
};

// Throws ConfigError naming the sweep file's line and key when a point's task or arm file, or its
// controller's parameters, would be refused (an unknown key, a value of the wrong type or out of
// range), and the task file's own errors.
SweepPlan make_sweep_plan(const SweepFile& sweep, const std::string& out_dir);

}  // namespace purkinje::app
