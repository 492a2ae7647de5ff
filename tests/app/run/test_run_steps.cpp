// A run's steps called one by one in this process, on the mock HAL (task_run.hpp): what each
// step makes of the options, the files the trials write, a resume from a checkpoint, and the
// exit code each way a run can end. The controller is `hold` (torque mode): on the mock a
// torque command moves nothing (it becomes the measured effort), so the arm stays at the start
// pose and each trial's MAE is the desired trajectory's own distance from its first sample,
// which the test computes from the trajectory file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/exit_code.hpp"
#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/types/error.hpp"
#include "run/run_hardware.hpp"
#include "run/run_input.hpp"
#include "run/task_run.hpp"
#include "file_size_limit.hpp"
#include "run/checkpoint.hpp"
#include "run/memory_watchdog.hpp"
#include "run_on_mock.hpp"
#include "temp_dir.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {
namespace {

namespace fs = std::filesystem;

const std::string kCircle = testing::kCircleTask;

using testing::EveryTwoTrials;
using testing::hold_on_circle;
using testing::mock_at_start;
using testing::run_steps;
using testing::TempDir;
using testing::text_of;

std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(RunSteps, TheInputTakesTheOptionsOverTheTask) {
  RunOptions o = hold_on_circle(3, "/nonexistent");
  o.seed = 7;
  const RunInput in = read_run_input(o);
  EXPECT_EQ(in.task.trials, 3u);
  EXPECT_EQ(in.task.seed, 7u);
  EXPECT_EQ(in.controller_name, "hold");
  EXPECT_EQ(in.first_trial, 0u);
  // The circle is one movement: every trial plays segment 0.
  EXPECT_EQ(in.segments, std::vector<std::uint32_t>(3, 0));
  // The arm starts where the first trial's trajectory does.
  ASSERT_EQ(in.task.arm.initial_position_rad.size(), in.trajectory.dof);
  for (std::size_t j = 0; j < in.trajectory.dof; ++j)
    EXPECT_EQ(in.task.arm.initial_position_rad[j], in.trajectory.sample(0, 0).position_rad[j]);
}

TEST(RunSteps, ZeroTrialsIsAUsageError) {
  try {
    read_run_input(hold_on_circle(0, "/nonexistent"));
    FAIL() << "a run of 0 trials was accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--trials: expected a positive number of trials, got 0");
    EXPECT_EQ(exit_code_for(e), kExitUsage);
  }
}

TEST(RunSteps, ARunOnTheMockWritesItsTrialsScoredAgainstTheTrajectory) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  ASSERT_EQ(run_steps(hold_on_circle(3, out)), kExitOk);

  const auto rows = csv_rows(out / "trials.csv");
  ASSERT_EQ(rows.size(), 4u);  // the header, 3 trials
  // The arm never leaves the start pose q0: the MAE of every trial is mean_k mean_j |q_des[k][j] - q0[j]|
  // over s0..w1 (the paper's eqs. 3-4).
  const Trajectory t = read_run_input(hold_on_circle(3, out)).trajectory;
  double expected = 0.0;
  for (std::size_t k = 0; k < t.samples_per_segment; ++k)
    for (std::size_t j = 0; j < kMaeJoints; ++j)
      expected += std::abs(t.sample(0, k).position_rad[j] - t.sample(0, 0).position_rad[j]);
  expected /= static_cast<double>(t.samples_per_segment * kMaeJoints);
  for (std::size_t trial = 0; trial < 3; ++trial) {
    const auto& row = rows[trial + 1];
    ASSERT_EQ(row.size(), 15u);
    EXPECT_EQ(row[0], std::to_string(trial));
    EXPECT_EQ(row[2], "hold");
    EXPECT_NEAR(std::stod(row[3]), expected, 1e-8 * expected);  // trials.csv keeps 9 digits
  }
  const std::string summary = text_of(out / "summary.json");
  EXPECT_NE(summary.find("\"hal\": \"mock\""), std::string::npos);
  EXPECT_NE(summary.find("\"trials\": 3"), std::string::npos);
  // --telemetry first-last: trials 0 and 2, every tick of each.
  EXPECT_EQ(csv_rows(out / "telemetry.csv").size(), 1 + 2 * t.samples_per_segment);
  EXPECT_TRUE(fs::exists(out / "run-record.txt"));
  EXPECT_FALSE(fs::exists(out / "control.sock"));  // the socket goes with the run
}

// A plugin that allocates 1 MiB per tick (against the contract): the memory watchdog e-stops the
// loop once the process has grown past its bound (256 MiB over a test's small baseline), long
// before the plugin's 512 MiB are spent; the run ends with exit 1 and both faults recorded.
TEST(RunSteps, AControllerThatAllocatesEveryTickIsStoppedByTheMemoryWatchdog) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  RunOptions o = hold_on_circle(3, out);
  o.controller = std::string(PURKINJE_TEST_APP_PLUGIN_DIR) + "/libpurkinje_leaky.so";
  EXPECT_EQ(run_steps(o), kExitFailure);
  const std::string summary = text_of(out / "summary.json");
  EXPECT_NE(summary.find("\"kind\": \"memory\""), std::string::npos) << summary;
  // The bound is at least 256 MiB (more where the process starts larger, e.g. under a sanitizer).
  EXPECT_NE(summary.find(" MiB allowed: a controller allocates on the RT path"), std::string::npos) << summary;
  EXPECT_NE(summary.find("emergency stop by the memory watchdog"), std::string::npos) << summary;
  EXPECT_GE(memory_growth_limit_bytes(0), kMinMemoryGrowthBytes);
  EXPECT_EQ(memory_growth_limit_bytes(1ull << 30), 1ull << 30);  // a large process may double
}

// Five trials of hold on the circle, stopped as asked after trial 3 (a checkpoint every two):
// a run to resume from its checkpoint after trial 2.
void run_stopped_after_three(const fs::path& out) {
  EveryTwoTrials stop_after_three(3);
  RunOptions first = hold_on_circle(5, out);
  first.hooks = &stop_after_three;
  ASSERT_EQ(run_steps(first), kExitOk);  // stopped as asked, not interrupted
}

RunOptions resume_of(const fs::path& out, EveryTwoTrials& hooks) {
  RunOptions again;
  again.resume_dir = out.string();
  again.hooks = &hooks;
  return again;
}

TEST(RunSteps, AResumedRunGoesOnFromItsCheckpointWithTheSameRows) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  ASSERT_NO_FATAL_FAILURE(run_stopped_after_three(out));
  const auto before = csv_rows(out / "trials.csv");
  ASSERT_EQ(before.size(), 4u);

  EveryTwoTrials no_stop(99);
  const RunOptions again = resume_of(out, no_stop);
  const RunInput in = read_run_input(again);
  EXPECT_EQ(in.first_trial, 2u);  // the checkpoint after trial 2; trial 3 was not checkpointed
  EXPECT_EQ(in.task.trials, 5u);
  EXPECT_EQ(in.controller_name, "hold");
  ASSERT_EQ(run_steps(again), kExitOk);

  const auto after = csv_rows(out / "trials.csv");
  ASSERT_EQ(after.size(), 6u);
  for (std::size_t r = 1; r <= 2; ++r)  // trials 0 and 1, kept: the same rows, tick time aside
    EXPECT_EQ(std::vector<std::string>(after[r].begin(), after[r].end() - 1),
              std::vector<std::string>(before[r].begin(), before[r].end() - 1));
  // Trial 2, played again: the same same-instant MAE, overall and per joint. Its delay-aligned
  // MAE starts without the 50 ms history, as trial 0's does (the resume restarts the delay lines).
  EXPECT_EQ(after[3][3], before[3][3]);
  for (std::size_t c = 5; c <= 10; ++c) EXPECT_EQ(after[3][c], before[3][c]) << "column " << c;
  EXPECT_NE(text_of(out / "summary.json").find("\"resumed_at_trial\": 2"), std::string::npos);
}

// A state file in the folder that this run did not write (here planted before the resume; a
// run's earlier part, or its earlier controller) stayed beside a summary.json saying none was saved.
TEST(RunSteps, AControllerStateTheRunDidNotSaveIsNotLeftInTheFolder) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  ASSERT_NO_FATAL_FAILURE(run_stopped_after_three(out));
  std::ofstream(out / "controller_state.bin") << "an earlier controller's state";
  EveryTwoTrials no_stop(99);
  ASSERT_EQ(run_steps(resume_of(out, no_stop)), kExitOk);
  EXPECT_NE(text_of(out / "summary.json").find("\"controller_state_saved\": false"), std::string::npos)
      << text_of(out / "summary.json");  // hold has no learned state
  EXPECT_FALSE(fs::exists(out / "controller_state.bin"));
}

// A write that fails on a full disk left its 0-byte (or torn) temporary beside the last good file.
TEST(RunSteps, AnAtomicWriteThatFailsLeavesNoTemporary) {
  TempDir dir;
  const fs::path record = dir.path() / "progress.txt";
  std::ofstream(record) << "the last good record\n";
  {
    purkinje::testing::FileSizeLimit full(0);
    ASSERT_TRUE(full.ok());
    EXPECT_THROW(write_file_atomically(record.string(), std::string(4096, 'x')), ResourceError);
  }
  EXPECT_FALSE(fs::exists(dir.path() / "progress.txt.tmp"));
  EXPECT_EQ(text_of(record), "the last good record\n");
}

TEST(RunSteps, AControllerTheHalCannotRunIsAUsageErrorBeforeAnyFile) {
  TempDir dir;
  RunOptions o = hold_on_circle(1, dir.path() / "run");
  o.controller = "position";
  try {
    run_steps(o, {CommandMode::kTorque});
    FAIL() << "a position controller ran on a torque-only arm";
  } catch (const std::exception& e) {
    EXPECT_EQ(exit_code_for(e), kExitUsage) << e.what();
    EXPECT_NE(std::string(e.what()).find("position"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "run"));
}

// A trajectory that creeps (0.0003 rad a sample, 0.15 rad/s: no jump) past s0's URDF limit
// 1.70168 rad is refused at step 1, before any hardware: the first sample past
// 1.70168 - kPositionLimitMarginRad (0.1) = 1.60168 rad is 1.5 + 0.0003 k with k = 339 (1.6017), on line 340.
TEST(RunSteps, ATrajectoryCreepingPastAJointLimitIsRefusedBeforeTheHardware) {
  TempDir dir;
  std::string samples;
  for (int k = 0; k < 1000; ++k) samples += std::to_string(1.5 + 0.0003 * k) + " -0.2 0 1.0 0 0.5 0\n";
  const std::string trajectory = dir.write("creep.txt", samples);
  std::string task = text_of(kCircle);
  task.replace(task.find("../arm/"), 7, std::string(PURKINJE_SOURCE_DIR) + "/config/arm/");
  const std::size_t position = task.find("  position: ");
  task.replace(position, task.find('\n', task.find("  velocity: ")) - position, "  position: " + trajectory);
  RunOptions o = hold_on_circle(1, dir.path() / "run");
  o.task_path = dir.write("creep.yaml", task);
  try {
    read_run_input(o);
    FAIL() << "a trajectory past s0's limit was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), trajectory + ":340: left_s0 = 1.6017 rad, expected at most 1.60168 rad "
                                     "(the URDF's <limit upper> 1.70168 rad less a 0.1 rad margin)");
    EXPECT_EQ(exit_code_for(e), kExitUsage);
  }
  EXPECT_FALSE(fs::exists(dir.path() / "run"));
}

// A HAL that stops answering in the middle of trial 1: the loop stops, the run keeps trial 0.
class FailingHardware final : public HardwareInterface {
 public:
  FailingHardware(HardwareInterface& inner, std::uint64_t good_reads) : inner_(inner), left_(good_reads) {}
  const char* name() const noexcept override { return "failing"; }
  std::size_t dof() const noexcept override { return inner_.dof(); }
  std::vector<std::string> joint_names() const override { return inner_.joint_names(); }
  JointVector effort_limit_nm() const noexcept override { return inner_.effort_limit_nm(); }
  bool supports(CommandMode mode) const noexcept override { return inner_.supports(mode); }
  bool steps_time() const noexcept override { return inner_.steps_time(); }
  Status read(JointState& state) noexcept override {
    if (left_ == 0) return Status::error("failing: the bus went quiet");
    --left_;
    return inner_.read(state);
  }
  Status write(const JointCommand& command) noexcept override { return inner_.write(command); }

 private:
  HardwareInterface& inner_;
  std::uint64_t left_;
};

TEST(RunSteps, ALoopThatStopsOnAFaultEndsTheRunWithExitOne) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  RunInput input = read_run_input(hold_on_circle(3, out));
  hal::MockHardware mock = mock_at_start(input);
  FailingHardware failing(mock, input.task.samples_per_trial + input.task.samples_per_trial / 2);
  RunHardware hardware = given_hardware(failing);
  TaskRun run(std::move(input), hardware);
  run.open_outputs();
  run.run_trials();
  run.finish();
  EXPECT_EQ(run.exit_code(), kExitFailure);
  EXPECT_EQ(run.totals().trials_completed, 1u);
  EXPECT_EQ(run.totals().error.rfind("trial 1: ", 0), 0u) << run.totals().error;
  EXPECT_NE(run.totals().error.find("the bus went quiet"), std::string::npos) << run.totals().error;
  EXPECT_EQ(csv_rows(out / "trials.csv").size(), 2u);
  EXPECT_NE(text_of(out / "summary.json").find("the bus went quiet"), std::string::npos);
}

}  // namespace
}  // namespace purkinje::app
