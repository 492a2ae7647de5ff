// Swapping controllers in the `purkinje` program as a user does it: switches a task schedules
// by trial, `purkinje ctl` against a running `purkinje run`, plugins that fail to load while
// it runs, a plugin that outputs NaN, and the cerebellum's error after a swap away and back.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace {

using purkinje::app::testing::ChildProcess;
using purkinje::app::testing::joined;
using purkinje::app::testing::lines_of;
using purkinje::app::testing::read_text;
using purkinje::app::testing::run_program;
using purkinje::app::testing::TempDir;
namespace fs = std::filesystem;

const std::string kSource = PURKINJE_SOURCE_DIR;
const std::string kBadPlugins = PURKINJE_TEST_BAD_PLUGIN_DIR;
const std::string kNanPlugin = std::string(PURKINJE_TEST_APP_PLUGIN_DIR) + "/libpurkinje_nan_torque.so";

// circle.yaml with absolute paths and `extra` appended (top-level keys).
std::string circle_task(const TempDir& dir, const std::string& extra) {
  std::string text = read_text(kSource + "/config/tasks/circle.yaml");
  for (std::size_t at = text.find(" ../"); at != std::string::npos; at = text.find(" ../", at + 1))
    text.replace(at + 1, 3, kSource + "/config/");
  return dir.write("task.yaml", text + extra);
}

// trials.csv's controller column.
std::vector<std::string> trial_controllers(const fs::path& csv) {
  std::vector<std::string> out;
  const std::vector<std::string> rows = lines_of(read_text(csv));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto a = rows[i].find(','), b = rows[i].find(',', a + 1), c = rows[i].find(',', b + 1);
    out.push_back(rows[i].substr(b + 1, c - b - 1));
  }
  return out;
}

struct Event {
  std::uint64_t trial = 0;
  std::string kind, from, to;
};

// summary.json's totals.events (flat objects, written by JsonWriter one field a line).
std::vector<Event> events_of(const std::string& summary) {
  std::vector<Event> out;
  const auto begin = summary.find("\"events\": [");
  if (begin == std::string::npos) return out;
  const std::string block = summary.substr(begin, summary.find(']', begin) - begin);
  const std::regex object(
      "\"trial\": (\\d+),\\s*\"tick\": \\d+,\\s*\"kind\": \"([a-z_]+)\",\\s*\"from\": \"([^\"]*)\",\\s*\"to\": \"([^\"]*)\"");
  for (std::sregex_iterator m(block.begin(), block.end(), object), end; m != end; ++m)
    out.push_back({std::stoull((*m)[1]), (*m)[2], (*m)[3], (*m)[4]});
  return out;
}

// Polls until `done` or `bound_s` passed.
template <class Done>
bool wait_until(Done done, double bound_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(bound_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// A `purkinje run` in the background; its control socket appears once it composed the run.
class BackgroundRun {
 public:
  BackgroundRun(const TempDir& dir, const std::string& args)
      : out_(dir.path() / "run"),
        process_(PURKINJE_PROGRAM, split(args + " --out " + out_.string()), kSource,
                 (dir.path() / "run.log").string()) {}
  const fs::path& out() const { return out_; }
  bool wait_for_socket(double bound_s) const {
    return wait_until([&] { return fs::is_socket(out_ / "control.sock"); }, bound_s);
  }
  // Until trials.csv holds `trials` rows.
  bool wait_for_trials(std::size_t trials, double bound_s) const {
    return wait_until([&] { return lines_of(read_text(out_ / "trials.csv")).size() >= trials + 1; }, bound_s);
  }
  ChildProcess& process() { return process_; }

 private:
  static std::vector<std::string> split(const std::string& args) {
    std::vector<std::string> out;
    std::istringstream in(args);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
  }
  fs::path out_;
  ChildProcess process_;
};

TEST(SwapProgram, CtlWithoutARunIsOneLineAndFails) {
  TempDir dir;
  const auto r = run_program("ctl --run '" + (dir.path() / "nothing").string() + "' status", dir);
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
  EXPECT_NE(r.err_lines[0].find("no run at"), std::string::npos) << r.err_lines[0];
  const auto bad = run_program("ctl --run '" + dir.path().string() + "' jump", dir);
  EXPECT_EQ(bad.exit_code, 2);
  ASSERT_EQ(bad.err_lines.size(), 1u) << joined(bad.err_lines);
  EXPECT_NE(bad.err_lines[0].find("expected status, stop, estop, switch NAME or load PATH"), std::string::npos);
}

// ctl against a running run: status names the active controller, a switch takes over, a bad
// name and broken plugins get ok:false (non-zero exit) and leave the loop as it was, stop ends it.
TEST(SwapProgram, CtlSwitchesLoadsAndStopsARunningRun) {
  TempDir dir;
  BackgroundRun run(dir, "run config/tasks/circle.yaml --controller position --trials 100000 --telemetry none");
  ASSERT_TRUE(run.wait_for_socket(60.0)) << read_text(dir.path() / "run.log");
  const std::string ctl = "ctl --run '" + run.out().string() + "' ";
  EXPECT_EQ(fs::status(run.out() / "control.sock").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);

  const auto status = run_program(ctl + "status", dir);
  EXPECT_EQ(status.exit_code, 0) << joined(status.err_lines);
  EXPECT_NE(status.out.find("\"active\":\"position\""), std::string::npos) << status.out;
  // No fallback named: the safest one the arm offers, the loop's own position hold.
  EXPECT_NE(status.out.find("\"fallback\":\"loop-hold\""), std::string::npos) << status.out;

  ASSERT_TRUE(run.wait_for_trials(1, 60.0)) << read_text(dir.path() / "run.log");
  const auto to_hold = run_program(ctl + "switch hold", dir);
  EXPECT_EQ(to_hold.exit_code, 0) << to_hold.out << joined(to_hold.err_lines);
  EXPECT_NE(to_hold.out.find("\"active\":\"hold\""), std::string::npos) << to_hold.out;

  const auto unknown = run_program(ctl + "switch no_such_controller", dir);
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.out.find("\"ok\":false"), std::string::npos) << unknown.out;
  EXPECT_NE(unknown.out.find("no such controller"), std::string::npos) << unknown.out;

  const auto throws = run_program(ctl + "load " + kBadPlugins + "/libpurkinje_throwing.so", dir);
  EXPECT_EQ(throws.exit_code, 1);
  EXPECT_NE(throws.out.find("\"ok\":false"), std::string::npos) << throws.out;
  EXPECT_NE(throws.out.find("gain table is empty"), std::string::npos) << throws.out;
  const auto abi = run_program(ctl + "load " + kBadPlugins + "/libpurkinje_bad_abi.so", dir);
  EXPECT_EQ(abi.exit_code, 1);
  EXPECT_NE(abi.out.find("\"ok\":false"), std::string::npos) << abi.out;
  EXPECT_NE(abi.out.find("ABI"), std::string::npos) << abi.out;

  // The loop went on untouched: hold in charge, nothing loaded, no fault, ticks advancing.
  const auto after = run_program(ctl + "status", dir);
  EXPECT_EQ(after.exit_code, 0);
  EXPECT_NE(after.out.find("\"active\":\"hold\""), std::string::npos) << after.out;
  EXPECT_NE(after.out.find("\"loaded\":[\"position\",\"hold\"]"), std::string::npos) << after.out;
  EXPECT_NE(after.out.find("\"events_total\":1,"), std::string::npos) << after.out;

  const std::size_t trials_before = lines_of(read_text(run.out() / "trials.csv")).size() - 1;
  ASSERT_TRUE(run.wait_for_trials(trials_before + 1, 60.0)) << read_text(dir.path() / "run.log");
  const auto stop = run_program(ctl + "stop", dir);
  EXPECT_EQ(stop.exit_code, 0) << stop.out;
  const std::optional<int> code = run.process().wait_exit(60.0);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << read_text(dir.path() / "run.log");
  EXPECT_FALSE(fs::exists(run.out() / "control.sock"));

  const std::string summary = read_text(run.out() / "summary.json");
  EXPECT_NE(summary.find("\"stopped_by_request\": true"), std::string::npos) << summary;
  const std::vector<Event> events = events_of(summary);
  ASSERT_EQ(events.size(), 1u) << summary;
  EXPECT_EQ(events[0].kind, "switched");
  EXPECT_EQ(events[0].from, "position");
  EXPECT_EQ(events[0].to, "hold");
  // trials.csv names the controller in charge at each trial's end: position until the switch's
  // trial, hold from then on.
  const std::vector<std::string> named = trial_controllers(run.out() / "trials.csv");
  ASSERT_GE(named.size(), 2u);
  EXPECT_EQ(named.front(), "position");
  EXPECT_EQ(named.back(), "hold");
  for (std::size_t t = 0; t < named.size(); ++t)
    EXPECT_EQ(named[t], t < events[0].trial ? "position" : "hold") << "trial " << t;
}

// A plugin whose output turns NaN, scheduled by the task: the loop hands the arm to the fallback
// in that tick (none named: the loop's own POSITION hold at the measured pose, not the torque
// `hold` that let the arm sag), the run completes, summary.json records both events and the
// trial's row in trials.csv names the fault.
TEST(SwapProgram, APluginThatOutputsNanFallsBackToThePositionHold) {
  TempDir dir;
  const std::string task =
      circle_task(dir, "switches:\n  - {trial: 1, controller: " + kNanPlugin + "}\n");
  const fs::path out = dir.path() / "run";
  const auto r = run_program("run '" + task + "' --controller position --trials 3 --telemetry none --out '" +
                                 out.string() + "'",
                             dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines);
  const std::vector<Event> events = events_of(read_text(out / "summary.json"));
  ASSERT_EQ(events.size(), 2u) << read_text(out / "summary.json");
  EXPECT_EQ(events[0].kind, "switched");
  EXPECT_EQ(events[0].trial, 1u);
  EXPECT_EQ(events[0].to, "nan_torque");
  EXPECT_EQ(events[1].kind, "non_finite");
  EXPECT_EQ(events[1].trial, 1u);
  EXPECT_EQ(events[1].from, "nan_torque");
  EXPECT_EQ(events[1].to, "loop-hold");
  EXPECT_EQ(trial_controllers(out / "trials.csv"), (std::vector<std::string>{"position", "loop-hold", "loop-hold"}));
  const std::vector<std::string> rows = lines_of(read_text(out / "trials.csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[2].substr(rows[2].rfind(',') + 1), "non_finite>loop-hold") << rows[2];
  EXPECT_EQ(rows[1].back(), ',') << "no fault in trial 0: an empty cell";
  EXPECT_EQ(rows[3].back(), ',') << "the hold went on, no new fault in trial 2";
}

TEST(SwapProgram, AScheduledSwitchToAnUnknownPluginIsAConfigErrorNamingTheLine) {
  TempDir dir;
  const std::string task = circle_task(dir, "switches:\n  - {trial: 1, controller: no_such_plugin}\n");
  const auto r = run_program("run '" + task + "' --controller position --trials 2 --out '" +
                                 (dir.path() / "run").string() + "'",
                             dir);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
  EXPECT_NE(r.err_lines[0].find(task + ":"), std::string::npos) << r.err_lines[0];
  EXPECT_NE(r.err_lines[0].find("switches[0].controller: "), std::string::npos) << r.err_lines[0];
  EXPECT_NE(r.err_lines[0].find("libpurkinje_no_such_plugin.so"), std::string::npos) << r.err_lines[0];
}

}  // namespace
