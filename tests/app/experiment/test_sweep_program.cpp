// `purkinje experiment sweep` end to end on this machine: each stage a child `purkinje run`,
// the report's numbers exactly the ones the stages' own trials.csv give, a failing stage
// reported with its log while the others finish, and --resume running only what is missing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "sweep_fixture.hpp"

namespace purkinje::app::testing {
namespace {

namespace fs = std::filesystem;

// The mean of the last two trials' mae_rad of a stage.
double final_window(const fs::path& out, const std::string& stage) {
  const std::vector<double> mae = trials_column(out / stage / "trials.csv", "mae_rad");
  EXPECT_EQ(mae.size(), 3u) << stage;
  return mae.size() == 3 ? (mae[1] + mae[2]) / 2.0 : 0.0;
}

TEST(ExperimentSweep, ReportHoldsTheStagesOwnNumbers) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const ProgramResult r = run_program("experiment sweep '" + small_sweep(dir) + "' --out '" + out.string() + "' --jobs 2", dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  const std::vector<std::string> rows = lines_of(read_text(out / "sweep.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], "point,controllers.position.command_smoothing_s,seeds,final_mae_mean_rad,final_mae_sd_rad,"
                     "final_mae_aligned_mean_rad,final_mae_aligned_sd_rad");
  for (int point = 0; point < 2; ++point) {
    const double a = final_window(out, "point-" + std::to_string(point) + "-seed-1");
    const double b = final_window(out, "point-" + std::to_string(point) + "-seed-2");
    // The mean and the sample sd (n - 1) of two numbers: (a + b) / 2 and |a - b| / sqrt(2).
    std::vector<std::string> cells;
    std::stringstream in(rows[1 + point]);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 7u);
    EXPECT_EQ(cells[2], "2");
    EXPECT_NEAR(std::stod(cells[3]), (a + b) / 2.0, 5e-7) << "printed to 6 decimals";
    EXPECT_NEAR(std::stod(cells[4]), std::fabs(a - b) / std::sqrt(2.0), 5e-7);
  }
  // A command smoothed over 0.1 s lags the reference: the arm tracks worse than unsmoothed.
  EXPECT_GT(final_window(out, "point-1-seed-1"), final_window(out, "point-0-seed-1"));
  EXPECT_NE(read_text(out / "SWEEP.md").find("| 0.1 | 2 |"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "results" / "controllers-position-command_smoothing_s.png"));
}

TEST(ExperimentSweep, FailingStageIsReportedWithItsLogAndTheOthersFinish) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const ProgramResult r = run_program("experiment sweep '" + leaky_sweep(dir) + "' --out '" + out.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 1);
  const std::string err = joined(r.err_lines);
  EXPECT_NE(err.find("stage point-1-seed-1: FAILED (exit code 1), see " + (out / "point-1-seed-1" / "run.log").string()),
            std::string::npos) << err;
  EXPECT_NE(read_text(out / "point-1-seed-1" / "run.log").find("resident memory grew"), std::string::npos);
  EXPECT_EQ(trials_column(out / "point-0-seed-2" / "trials.csv", "mae_rad").size(), 3u);
  // --resume keeps the finished stages (their trials.csv untouched) and runs the failed ones again.
  const auto kept = fs::last_write_time(out / "point-0-seed-1" / "trials.csv");
  const ProgramResult again = run_program("experiment sweep '" + leaky_sweep(dir) + "' --out '" + out.string() + "' --resume", dir);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_EQ(fs::last_write_time(out / "point-0-seed-1" / "trials.csv"), kept);
  EXPECT_NE(joined(again.err_lines).find("stage point-1-seed-2: FAILED"), std::string::npos);
  EXPECT_EQ(joined(again.err_lines).find("stage point-0-seed-1:"), std::string::npos) << "kept, not run again";
}

// A value the plugin's configure refuses (1000 s of smoothing, past its 10 s bound) is found by
// configuring each point's controller before any stage starts.
TEST(ExperimentSweep, ControllerParameterThePluginRefusesExitsTwoBeforeAnythingRuns) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const ProgramResult r =
      run_program("experiment sweep '" + small_sweep(dir, "[0.0, 1000]") + "' --out '" + out.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2);
  const std::string err = joined(r.err_lines);
  EXPECT_NE(err.find("small.yaml:7:5: parameters: controllers.position.command_smoothing_s: a value the task refuses"),
            std::string::npos) << err;
  EXPECT_NE(err.find("expected values in [0.000000, 10.000000], got 1000"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

// A sweep killed before it wrote stages.csv (kill -9, a lost login node): each finished stage's
// own exit_code file keeps it finished for --resume.
TEST(ExperimentSweep, ResumeWithoutStagesCsvKeepsTheStagesThatFinished) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const std::string sweep = small_sweep(dir);
  ASSERT_EQ(run_program("experiment sweep '" + sweep + "' --out '" + out.string() + "'", dir).exit_code, 0);
  ASSERT_TRUE(fs::remove(out / "stages.csv"));
  fs::remove(out / "point-1-seed-2" / "exit_code");  // this one died with the command
  const auto kept = fs::last_write_time(out / "point-0-seed-1" / "trials.csv");
  const ProgramResult again = run_program("experiment sweep '" + sweep + "' --out '" + out.string() + "' --resume", dir);
  ASSERT_EQ(again.exit_code, 0) << joined(again.err_lines);
  EXPECT_EQ(fs::last_write_time(out / "point-0-seed-1" / "trials.csv"), kept);
  const std::string err = joined(again.err_lines);
  EXPECT_NE(err.find("stage point-1-seed-2: done"), std::string::npos) << err;
  for (const char* finished : {"point-0-seed-1", "point-0-seed-2", "point-1-seed-1"})
    EXPECT_EQ(err.find(std::string("stage ") + finished + ":"), std::string::npos) << finished << " kept, not run again";
}

TEST(ExperimentSweep, BadSweepFileExitsTwoBeforeAnythingRuns) {
  TempDir dir;
  const std::string file = dir.write("bad.yaml", std::string("task: ") + PURKINJE_SOURCE_DIR +
                                                     "/config/tasks/circle.yaml\ntrials: 3\nparameters:\n"
                                                     "  - {key: trials.order, values: [sequential, 5]}\n");
  const ProgramResult r = run_program("experiment sweep '" + file + "' --out '" + (dir.path() / "out").string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines.size(), 1u) << "the files are read before any controller is configured: " << joined(r.err_lines);
  EXPECT_NE(r.err_lines[0].find("bad.yaml:4:5: parameters: trials.order"), std::string::npos) << r.err_lines[0];
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace purkinje::app::testing
