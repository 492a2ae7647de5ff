// The cerebellum's learned weights survive a swap away and back, and learning continues: the
// circle, 30 trials of cerebellar learning from scratch, 5 trials of the position baseline
// (switches the task schedules), then the cerebellum again.
//
// Bounds, from the measured curve (lockstep runs are deterministic; trials.csv of this run):
// from scratch the delay-aligned MAE of trials 0-4 is 0.194 rad, trials 25-29 score 0.138 rad
// (their trial-to-trial scatter, sd 0.008 rad), the first trial back (35) 0.143 rad and trials
// 36-40 0.134 rad. The hand-over is bumpless: after position mode the cerebellum's 50 ms efferent
// line starts from the torque the springs carry, not from zero; a cerebellum that lost its
// weights would score as from scratch. Hence the five trials after the first
// one back are no worse than the last five before the swap away, and the first trial back, a
// single trial, no worse within twice their scatter: the network's spikes make any change of the
// arm's rounding move it by that much (first back minus the five before: -0.003 rad with
// RK-Merson, +0.001 to +0.005 with ROS2 at accuracies 0.9e-3 to 1.1e-3).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace {

using purkinje::app::testing::joined;
using purkinje::app::testing::lines_of;
using purkinje::app::testing::read_text;
using purkinje::app::testing::run_program;
using purkinje::app::testing::TempDir;
using purkinje::app::testing::trials_column;

constexpr std::size_t kLearn = 30, kAway = 5, kAfter = 6, kWindow = 5;

double mean(const std::vector<double>& v, std::size_t first, std::size_t count) {
  return std::accumulate(v.begin() + first, v.begin() + first + count, 0.0) / static_cast<double>(count);
}

TEST(SwapLearning, TheCerebellumKeepsWhatItLearnedAcrossASwapAwayAndBack) {
  TempDir dir;
  const std::string source = PURKINJE_SOURCE_DIR;
  std::string text = read_text(source + "/config/tasks/circle.yaml");
  for (std::size_t at = text.find(" ../"); at != std::string::npos; at = text.find(" ../", at + 1))
    text.replace(at + 1, 3, source + "/config/");
  text += "switches:\n  - {trial: " + std::to_string(kLearn) + ", controller: position}\n  - {trial: " +
          std::to_string(kLearn + kAway) + ", controller: cerebellar}\n";
  const std::string task = dir.write("swap_back.yaml", text);
  const auto out = dir.path() / "run";
  const std::size_t trials = kLearn + kAway + kAfter;
  const auto r = run_program("run '" + task + "' --controller cerebellar --telemetry none --trials " +
                                 std::to_string(trials) + " --out '" + out.string() + "'",
                             dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  const std::vector<double> mae = trials_column(out / "trials.csv", "mae_aligned_rad");
  ASSERT_EQ(mae.size(), trials);
  const std::vector<std::string> rows = lines_of(read_text(out / "trials.csv"));
  for (std::size_t t = 0; t < trials; ++t) {
    const bool away = t >= kLearn && t < kLearn + kAway;
    EXPECT_NE(rows[t + 1].find(away ? ",position," : ",cerebellar,"), std::string::npos) << rows[t + 1];
  }

  const double scratch = mean(mae, 0, kWindow);
  const double before = mean(mae, kLearn - kWindow, kWindow);
  const double first_back = mae[kLearn + kAway];
  double spread = 0.0;  // sample sd of the five trials before
  for (std::size_t t = kLearn - kWindow; t < kLearn; ++t) spread += (mae[t] - before) * (mae[t] - before);
  const double scatter = std::sqrt(spread / static_cast<double>(kWindow - 1));
  const double after = mean(mae, kLearn + kAway + 1, kWindow);
  std::printf("[ report ] aligned MAE: from scratch %.4f, before the swap away %.4f, first trial back %.4f "
              "(keeps %.0f %% of the learning), the next %zu %.4f rad; scatter before %.4f rad\n",
              scratch, before, first_back, 100.0 * (scratch - first_back) / (scratch - before), kWindow, after,
              scatter);
  RecordProperty("mae_before_swap_rad", std::to_string(before));
  RecordProperty("mae_first_back_rad", std::to_string(first_back));
  ASSERT_LT(before, scratch);  // it learned at all
  EXPECT_LE(first_back, before + 2.0 * scatter);
  EXPECT_LE(after, before);
}

}  // namespace
