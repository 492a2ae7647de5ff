// The `purkinje` program as a user runs it: exit codes, one-line errors, the files a run writes.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <optional>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace {

using purkinje::app::testing::ChildProcess;
using purkinje::app::testing::joined;
using purkinje::app::testing::lines_of;
using purkinje::app::testing::read_text;
using purkinje::app::testing::TempDir;
using Result = purkinje::app::testing::ProgramResult;
namespace fs = std::filesystem;

const std::string kSource = PURKINJE_SOURCE_DIR;

Result run(const std::string& args, const TempDir& dir) { return purkinje::app::testing::run_program(args, dir); }

// circle.yaml with its paths absolute, so a copy in a temp folder finds its files.
std::string circle_with_absolute_paths() {
  std::string text = read_text(kSource + "/config/tasks/circle.yaml");
  for (std::size_t at = text.find(" ../"); at != std::string::npos; at = text.find(" ../", at + 1))
    text.replace(at + 1, 3, kSource + "/config/");
  return text;
}

TEST(Program, PluginsListsHoldWithItsAbiVersion) {
  TempDir dir;
  const Result r = run("plugins", dir);
  EXPECT_EQ(r.exit_code, 0) << joined(r.err_lines);
  EXPECT_NE(r.out.find("hold         abi 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("position     abi 2"), std::string::npos) << r.out;
}

// Two trials of the circle with the factory-like position baseline: the files a run promises,
// and a tracking bound. Bound: the paper's factory position control on the real Baxter scores
// 0.077 rad on this circle (Table III); the simulated arm with the maker's Gazebo gains lacks
// the real arm's friction and backlash and must track at least that well.
TEST(Program, RunCircleWithThePositionBaselineWritesTheResults) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  const Result r = run("run config/tasks/circle.yaml --controller position --trials 2 --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);

  const std::vector<std::string> rows = lines_of(read_text(out / "trials.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0],
            "trial,task,controller,mae_rad,mae_aligned_rad,mae_s0_rad,mae_s1_rad,mae_e0_rad,mae_e1_rad,mae_w0_rad,"
            "mae_w1_rad,max_abs_err_rad,torque_rms_nm,overruns,tick_p99_us,faults");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::vector<std::string> cells;
    std::istringstream in(rows[i]);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 15u) << rows[i];
    EXPECT_EQ(cells[0], std::to_string(i - 1));
    EXPECT_EQ(cells[1], "circle");
    EXPECT_EQ(cells[2], "position");
    const double mae = std::stod(cells[3]), aligned = std::stod(cells[4]);
    EXPECT_GT(mae, 0.0);
    EXPECT_LT(mae, 0.077) << "trial " << i - 1;
    // The PID loop lags far less than 50 ms, so comparing with the desired position 50 ms
    // earlier (the paper's cerebellar alignment) must score worse than the same instant.
    EXPECT_GT(aligned, mae) << "trial " << i - 1;
    EXPECT_GT(std::stod(cells[12]), 0.0);  // the arm is held against gravity: torque flows
  }

  const std::string summary = read_text(out / "summary.json");
  EXPECT_NE(summary.find("\"trials\": 2,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"yaml_cpp\": \"0.7"), std::string::npos);
  EXPECT_NE(summary.find("\"real_time_factor\""), std::string::npos);
  EXPECT_NE(summary.find("\"mae_aligned_last10_rad\""), std::string::npos);
  // first-last telemetry: both trials, 1000 rows each, plus the header.
  EXPECT_EQ(lines_of(read_text(out / "telemetry.csv")).size(), 2001u);
  for (const char* png : {"mae.png", "joints_first.png", "joints_last.png", "ee_path.png"}) {
    ASSERT_TRUE(fs::exists(out / png)) << png << "\n" << joined(r.err_lines);
    EXPECT_GT(fs::file_size(out / png), 1000u) << png;
    EXPECT_EQ(read_text(out / png).substr(1, 3), "PNG") << png;
  }
}

TEST(Program, BadPluginNameIsOneLineAndFails) {
  TempDir dir;
  const Result r = run("run config/tasks/circle.yaml --controller no_such_plugin --trials 1 --out '" +
                           (dir.path() / "run").string() + "'",
                       dir);
  EXPECT_NE(r.exit_code, 0);
  ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
  EXPECT_NE(r.err_lines[0].find("libpurkinje_no_such_plugin.so"), std::string::npos) << r.err_lines[0];
  EXPECT_NE(r.err_lines[0].find("lib/purkinje/plugins"), std::string::npos) << r.err_lines[0];
}

TEST(Program, BadConfigIsOneLineNamingFileAndLineWithExitCode2) {
  TempDir dir;
  std::string text = circle_with_absolute_paths();
  const std::string from = "samples_per_trial: 1000";
  text.replace(text.find(from), from.size(), "samples_per_trial: 1000.5");
  const std::string task = dir.write("typo.yaml", text);
  int line = 0;
  {
    std::istringstream in(text);
    std::string l;
    for (int n = 1; std::getline(in, l); ++n)
      if (l.find("1000.5") != std::string::npos) line = n;
  }
  const Result r = run("run '" + task + "' --controller position --trials 1 --out '" + (dir.path() / "run").string() + "'",
                       dir);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
  EXPECT_EQ(r.err_lines[0], "purkinje: " + task + ":" + std::to_string(line) +
                                ":22: trajectory.samples_per_trial: expected an integer in [2, 1000000], got '1000.5'");
}

TEST(Program, ParameterThePluginDoesNotTakeIsAnUnknownKey) {
  TempDir dir;
  std::string text = circle_with_absolute_paths();
  const std::string from = "  position: {}";
  text.replace(text.find(from), from.size(), "  position: {gain: 2.0}");
  const std::string task = dir.write("param.yaml", text);
  const Result r = run("run '" + task + "' --controller position --trials 1 --out '" + (dir.path() / "run").string() + "'",
                       dir);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
  EXPECT_NE(r.err_lines[0].find(task + ":"), std::string::npos) << r.err_lines[0];
  EXPECT_NE(r.err_lines[0].find("controllers.position.gain: unknown key"), std::string::npos) << r.err_lines[0];
}

// A block for a controller nobody runs (a typo of `cerebellar`) was ignored whole, with its keys.
TEST(Program, ParameterBlockOfNoControllerIsRefused) {
  TempDir dir;
  std::string text = circle_with_absolute_paths();
  const std::string from = "  hold: {}";
  text.replace(text.find(from), from.size(), "  hold: {}\n  cerebelar: {cells_per_side: 5}");
  const std::string task = dir.write("typo.yaml", text);
  const Result r = run("run '" + task + "' --controller position --trials 1 --out '" + (dir.path() / "run").string() + "'",
                       dir);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
  const std::size_t line = static_cast<std::size_t>(std::count(text.begin(), text.begin() + text.find("  cerebelar"), '\n')) + 1;
  EXPECT_EQ(r.err_lines[0].rfind("purkinje: " + task + ":" + std::to_string(line) +
                                     ":3: controllers.cerebelar: names no controller of this run and no plugin on the "
                                     "search path, expected one of ",
                                 0),
            0u)
      << r.err_lines[0];
  EXPECT_NE(r.err_lines[0].find("cerebellar, "), std::string::npos) << r.err_lines[0];
  EXPECT_FALSE(fs::exists(dir.path() / "run" / "trials.csv"));
}

// CLI11 reads `--seed -1` as 2^64 - 1 and a seed past 2^64 as 2^64 - 1: both ran, on another seed.
TEST(Program, SeedOutOfRangeIsRefusedNotWrapped) {
  TempDir dir;
  for (const std::string seed : {"-1", "18446744073709551617", "9007199254740993"}) {
    const Result r = run("run config/tasks/circle.yaml --controller position --trials 1 --seed=" + seed + " --out '" +
                             (dir.path() / "run").string() + "'",
                         dir);
    EXPECT_EQ(r.exit_code, 2) << seed;
    ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
    EXPECT_EQ(r.err_lines[0], "purkinje: run: --seed: expected an integer in [0, 9007199254740992] written in digits, got '" +
                                  seed + "'");
  }
}

// Each of these ended the run by its default action: no summary.json, the trial's rows and the
// socket left as they were. Handled as Ctrl-C is: the loop stops at its tick, the run is written up.
TEST(Program, HangupQuitUsr1AndPipeEndTheRunWithItsSummary) {
  TempDir dir;
  for (const int sig : {SIGHUP, SIGQUIT, SIGUSR1, SIGPIPE}) {
    const fs::path out = dir.path() / ("run-" + std::to_string(sig));
    ChildProcess run(PURKINJE_PROGRAM,
                     {"run", "config/tasks/circle.yaml", "--controller", "position", "--trials", "1000", "--telemetry",
                      "none", "--out", out.string()},
                     kSource, (dir.path() / "run.log").string());
    ASSERT_TRUE(run.started());
    // One trial scored (a header and a row) and the socket open: the run is under way.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!(fs::exists(out / "control.sock") && lines_of(read_text(out / "trials.csv")).size() >= 2) &&
           std::chrono::steady_clock::now() < deadline && !run.wait_exit(0.0))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_TRUE(fs::exists(out / "control.sock")) << read_text(dir.path() / "run.log");
    run.signal(sig);
    const std::optional<int> code = run.wait_exit(120.0);
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, 130) << "signal " << sig << ": " << read_text(dir.path() / "run.log");
    const std::string summary = read_text(out / "summary.json");
    EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos) << "signal " << sig << ": " << summary;
    EXPECT_FALSE(fs::exists(out / "control.sock")) << "signal " << sig;
  }
}

TEST(Program, BenchCerebellumPrintsTheControllersCostAsJson) {
  TempDir dir;
  const Result r = run("bench cerebellum --seconds 0.2 --json", dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  EXPECT_EQ(r.out.rfind("{\"engine\": \"fast\"", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"rt_factor\""), std::string::npos) << r.out;
}

TEST(Program, UsageErrorIsOneLineWithExitCode2) {
  TempDir dir;
  const Result r = run("run config/tasks/circle.yaml --trials zero", dir);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
  EXPECT_NE(r.err_lines[0].find("--trials"), std::string::npos) << r.err_lines[0];
}

}  // namespace
