// The cerebellum's learned weights survive a swap away and back, and learning continues: the
// circle, 30 trials of cerebellar learning from scratch, 5 trials of the position baseline
// (switches the task schedules), then the cerebellum again.
//
// Bounds, from the measured curve (lockstep runs are deterministic; trials.csv of this run):
// from scratch the delay-aligned MAE of trials 0-4 is 0.198 rad, trials 25-29 score 0.140 rad
// (trial-to-trial scatter ~0.005 rad), the first trial back (35) 0.131 rad and trials 36-40
// 0.132 rad. The hand-over is bumpless: after position mode the cerebellum's 50 ms efferent line
// starts from the torque the springs carry, not from zero; a cerebellum that lost its weights
// would score as from scratch. Hence, as the issue asks, the first trial back and the five after
// it are no worse than the last five before the swap away. The curve is the URDF arm's, so the
// test runs on it (the arm file without its identified `dynamics:`): what it checks, weights
// that survive a swap, is the controller's, not the arm's.
#include <gtest/gtest.h>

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
  std::string arm = read_text(source + "/config/arm/baxter_left.yaml");
  arm.replace(arm.find("urdf: ../"), 9, "urdf: " + source + "/config/");
  arm.erase(arm.find("\ndynamics: "), arm.find('\n', arm.find("\ndynamics: ") + 1) - arm.find("\ndynamics: "));
  text.replace(text.find("arm: " + source + "/config/arm/baxter_left.yaml"),
               ("arm: " + source + "/config/arm/baxter_left.yaml").size(), "arm: " + dir.write("urdf_arm.yaml", arm));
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
  const double after = mean(mae, kLearn + kAway + 1, kWindow);
  std::printf("[ report ] aligned MAE: from scratch %.4f, before the swap away %.4f, first trial back %.4f "
              "(keeps %.0f %% of the learning), the next %zu %.4f rad\n",
              scratch, before, first_back, 100.0 * (scratch - first_back) / (scratch - before), kWindow, after);
  RecordProperty("mae_before_swap_rad", std::to_string(before));
  RecordProperty("mae_first_back_rad", std::to_string(first_back));
  ASSERT_LT(before, scratch);  // it learned at all
  EXPECT_LE(first_back, before);
  EXPECT_LE(after, before);
}

}  // namespace
