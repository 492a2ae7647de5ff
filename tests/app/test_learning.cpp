// Closed loop: the cerebellar plugin learns the circle on the simulated arm from scratch.
// The paper's criterion for learning is the fall of the MAE per trial (Fig. 4g, Table III);
// here, with as few trials as still show it (PURKINJE_LEARNING_TRIALS: tests/app/CMakeLists.txt
// says why 200), the last 10 trials' MAE must be at most half the first 10's. Both windows use the delay-aligned MAE, the paper's definition for the
// cerebellar controller (actual vs the desired one efferent delay, 50 ms, earlier).
// And, as the paper's Table III does, the last window must beat the factory position control
// on the same task at the same instant (the `factory` plugin, docs/factory-baseline.md).
#include <gtest/gtest.h>

#include <numeric>
#include <string>
#include <vector>

#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace {

using purkinje::app::testing::joined;
using purkinje::app::testing::run_program;
using purkinje::app::testing::TempDir;
using purkinje::app::testing::trials_column;

constexpr int kTrials = PURKINJE_LEARNING_TRIALS;
constexpr std::size_t kWindow = 10;
// The factory control repeats itself to +-0.0004 rad per trial (Table III): a few trials suffice.
constexpr int kFactoryTrials = 5;

double window_mean(const std::vector<double>& v, std::size_t first) {
  return std::accumulate(v.begin() + first, v.begin() + first + kWindow, 0.0) / kWindow;
}

TEST(Learning, CerebellumHalvesItsCircleErrorFromScratch) {
  TempDir dir;
  const auto out = dir.path() / "cerebellar";
  const auto r = run_program("run config/tasks/circle.yaml --controller cerebellar --telemetry none --trials " +
                                 std::to_string(kTrials) + " --out '" + out.string() + "'",
                             dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  const std::vector<double> aligned = trials_column(out / "trials.csv", "mae_aligned_rad");
  ASSERT_EQ(aligned.size(), static_cast<std::size_t>(kTrials));

  const double first = window_mean(aligned, 0);
  const double last = window_mean(aligned, aligned.size() - kWindow);
  RecordProperty("mae_aligned_first10_rad", std::to_string(first));
  RecordProperty("mae_aligned_last10_rad", std::to_string(last));
  std::printf("cerebellar circle, %d trials: aligned MAE first 10 %.4f rad, last 10 %.4f rad\n", kTrials, first,
              last);
  EXPECT_LE(last, 0.5 * first);

  const auto factory_out = dir.path() / "factory";
  const auto f = run_program("run config/tasks/circle.yaml --controller factory --telemetry none --trials " +
                                 std::to_string(kFactoryTrials) + " --out '" + factory_out.string() + "'",
                             dir);
  ASSERT_EQ(f.exit_code, 0) << joined(f.err_lines);
  const std::vector<double> factory = trials_column(factory_out / "trials.csv", "mae_rad");
  ASSERT_EQ(factory.size(), static_cast<std::size_t>(kFactoryTrials));
  const double factory_mae = std::accumulate(factory.begin(), factory.end(), 0.0) / kFactoryTrials;
  RecordProperty("factory_mae_rad", std::to_string(factory_mae));
  std::printf("factory position control, circle: MAE %.4f rad\n", factory_mae);
  EXPECT_LT(last, factory_mae);
}

}  // namespace
