// `purkinje sim-robot` and `purkinje run --hal dds` as two processes on loopback, and the
// start approach. Every test has its own domain id (180..189) and runs
// with CYCLONEDDS_URI set to config/dds/cyclonedds-loopback.xml (see CMakeLists.txt).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "config/arm_config_file.hpp"
#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/identified_chain.hpp"
#include "dds_program_helpers.hpp"
#include "program_runner.hpp"
#include "run/start_approach.hpp"
#include "temp_dir.hpp"

namespace {

using purkinje::app::testing::ChildProcess;
using purkinje::app::testing::joined;
using purkinje::app::testing::lines_of;
using purkinje::app::testing::read_text;
using purkinje::app::testing::TempDir;
using purkinje::app::testing::trials_column;
using purkinje::app::testing::csv_column;
namespace fs = std::filesystem;
using purkinje::app::testing::dds_config;
using purkinje::app::testing::json_number;
using purkinje::app::testing::kPeriodS;
using purkinje::app::testing::kProgram;
using purkinje::app::testing::kSource;
using purkinje::app::testing::run_args;
using purkinje::app::testing::start_robot;
namespace app = purkinje::app;

// Mean over the trial's samples and s0..w1 of |qdot_des| (the task's velocity file).
double mean_reference_speed_rad_s() {
  std::ifstream in(kSource + "/config/trajectories/horizontalCircle_1000samples_2seconds_r12_velocity.txt");
  double sum = 0.0;
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    std::istringstream row(line);
    double v = 0.0;
    for (int j = 0; j < 6 && row >> v; ++j, ++n) sum += std::abs(v);
  }
  return sum / static_cast<double>(n);
}

// Two trials of the circle with the position controller, the arm in another process, score
// as the same two trials in-process. Tolerance: three ticks of the reference speed. Over DDS
// the arm takes each reference up to one tick late (transport, and the robot's tick phase
// against the controller's), the state scored is up to one tick old (the same on the way
// back), plus one tick of wall-clock jitter; a path tracked delta late moves each sample's
// error by at most |qdot| delta, so the MAE by at most mean |qdot| delta.
TEST(DdsProgram, CircleOverDdsScoresAsTheInProcessRun) {
  TempDir dir;
  const std::string config = dds_config(dir, 180);
  ChildProcess robot = start_robot(config, dir);
  ASSERT_TRUE(robot.started());

  const fs::path over_dds = dir.path() / "dds";
  const auto r = purkinje::app::testing::run_program(run_args(config, over_dds, 2, "none"), dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines) << read_text(dir.path() / "robot.log");
  const fs::path in_process = dir.path() / "sim";
  const auto s = purkinje::app::testing::run_program(
      "run config/tasks/circle.yaml --controller position --trials 2 --telemetry none --out '" + in_process.string() + "'",
      dir);
  ASSERT_EQ(s.exit_code, 0) << joined(s.err_lines);

  const std::vector<double> dds_mae = trials_column(over_dds / "trials.csv", "mae_rad");
  const std::vector<double> sim_mae = trials_column(in_process / "trials.csv", "mae_rad");
  ASSERT_EQ(dds_mae.size(), 2u);
  ASSERT_EQ(sim_mae.size(), 2u);
  const double tolerance_rad = mean_reference_speed_rad_s() * 3.0 * kPeriodS;
  for (std::size_t t = 0; t < 2; ++t)
    EXPECT_NEAR(dds_mae[t], sim_mae[t], tolerance_rad) << "trial " << t;

  const std::string summary = read_text(over_dds / "summary.json");
  EXPECT_NE(summary.find("\"hal\": \"dds\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"clock\": \"wall_clock\""), std::string::npos);
  EXPECT_NE(summary.find("\"faults\": []"), std::string::npos) << summary;
  EXPECT_GE(json_number(summary, "commands_published"), 2000.0);  // one per tick of the two trials, at least
  EXPECT_EQ(json_number(summary, "stale_episodes"), 0.0);

  // SIGTERM ends the robot cleanly, with its account of the commands it took.
  robot.signal(SIGTERM);
  const std::optional<int> code = robot.wait_exit(30.0);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << read_text(dir.path() / "robot.log");
  EXPECT_NE(read_text(dir.path() / "robot.log").find("(0 rejected)"), std::string::npos)
      << read_text(dir.path() / "robot.log");
}

// A summary.json fault entry: {"trial": .., "tick": .., "kind": "..", ...}.
struct Fault {
  std::string kind, what;
  std::uint64_t tick = 0;
};

// totals.faults only (totals.events repeats them beside the switches).
std::vector<Fault> faults_of(const std::string& full_summary) {
  std::vector<Fault> out;
  const std::size_t begin = full_summary.find("\"faults\": [");
  if (begin == std::string::npos) return out;
  const std::string summary = full_summary.substr(begin, full_summary.find("\"events\": [", begin) - begin);
  auto text_after = [&](std::size_t at, const std::string& key) {
    const std::size_t k = summary.find("\"" + key + "\": \"", at) + key.size() + 5;
    return summary.substr(k, summary.find('"', k) - k);
  };
  for (std::size_t at = summary.find("\"kind\": "); at != std::string::npos; at = summary.find("\"kind\": ", at + 1)) {
    Fault f;
    f.kind = text_after(at, "kind");
    f.what = text_after(at, "what");
    const std::size_t tick = summary.rfind("\"tick\": ", at);
    f.tick = std::stoull(summary.substr(tick + 8));
    out.push_back(f);
  }
  return out;
}

// Telemetry rows by tick: the q_ columns (after tick, time_s, compute_us) as text.
std::map<std::uint64_t, std::string> positions_by_tick(const std::string& csv, bool complete_lines_only) {
  std::vector<std::string> rows = lines_of(csv);
  if (complete_lines_only && !csv.empty() && csv.back() != '\n' && !rows.empty()) rows.pop_back();
  std::map<std::uint64_t, std::string> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::istringstream in(rows[i]);
    std::string cell, q;
    std::uint64_t tick = 0;
    for (int c = 0; c < 10 && std::getline(in, cell, ','); ++c) {
      if (c == 0) tick = std::stoull(cell);
      if (c >= 3) q += cell + ",";
    }
    out[tick] = q;
  }
  return out;
}

// True when the last `n` complete rows hold one state: the loop has read no fresh one for n ticks.
bool held_for(const fs::path& telemetry, std::size_t n) {
  if (!fs::exists(telemetry)) return false;
  const auto rows = positions_by_tick(read_text(telemetry), true);
  if (rows.size() < n) return false;
  auto it = rows.rbegin();
  const std::string last = it->second;
  for (std::size_t i = 0; i < n; ++i, ++it)
    if (it->second != last) return false;
  return true;
}

// The robot dies (SIGKILL: no DDS goodbye) during trial 1 or later. The controller side keeps
// the last good state for stale_after_ticks - 1 reads; the next read is stale: the loop
// suspends the controller and holds. A restarted robot's state resumes control, after a
// re-approach of the next trial's start, and the run records all three events.
// Nothing here is timed: each step waits for the event before it (the run's trials.csv, the
// held telemetry, the re-approached trial and one more), and `ctl stop` ends the run, so a
// restart slowed by a loaded machine cannot outlast the run (a fixed trial count let it).
TEST(DdsProgram, KillingTheRobotTriggersStaleStateAndRestartingItResumesControl) {
  constexpr std::uint64_t kStaleAfterTicks = 250;  // dds_config()'s
  TempDir dir;
  const std::string config = dds_config(dir, 181, 120.0);  // the first state: a bound only
  std::optional<ChildProcess> robot;
  robot.emplace(kProgram, std::vector<std::string>{"sim-robot", "--config", config, "--seconds", "600", "--realtime"},
                kSource, (dir.path() / "robot.log").string());
  ASSERT_TRUE(robot->started());
  const fs::path out = dir.path() / "dds";
  // Trials enough to outlast any restart; `ctl stop` ends the run once control is back.
  std::vector<std::string> args = {"run", "config/tasks/circle.yaml", "--controller", "position", "--trials", "1000",
                                   "--hal", "dds", "--dds-config", config, "--realtime", "--telemetry", "all",
                                   "--out", out.string()};
  ChildProcess controller(kProgram, args, kSource, (dir.path() / "run.log").string());
  ASSERT_TRUE(controller.started());

  // Bounds only decide failure: the approach takes about 4 s, a trial 2 s.
  auto eventually = [&](auto predicate) {
    for (int i = 0; i < 2400; ++i) {
      if (predicate()) return true;
      if (controller.wait_exit(0.0)) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  };
  const auto rows = [&] { return lines_of(read_text(out / "trials.csv")); };
  ASSERT_TRUE(eventually([&] { return rows().size() >= 2; }))
      << read_text(dir.path() / "run.log") << read_text(dir.path() / "robot.log");
  robot->signal(SIGKILL);
  ASSERT_EQ(robot->wait_exit(30.0), std::optional<int>(128 + SIGKILL));
  ASSERT_TRUE(eventually([&] { return held_for(out / "telemetry.csv", kStaleAfterTicks + 10); }))
      << "the loop stopped ticking or kept getting fresh state\n" << read_text(dir.path() / "run.log");
  robot.emplace(kProgram, std::vector<std::string>{"sim-robot", "--config", config, "--seconds", "600", "--realtime"},
                kSource, (dir.path() / "robot2.log").string());
  // The trial re-approached (its faults cell says so) and one more after it, under control.
  const auto reapproached_then_one_more = [&] {
    const std::vector<std::string> r = rows();
    for (std::size_t i = 1; i + 1 < r.size(); ++i)
      if (r[i].find("reapproach>position") != std::string::npos) return true;
    return false;
  };
  ASSERT_TRUE(eventually(reapproached_then_one_more))
      << read_text(out / "trials.csv") << read_text(dir.path() / "robot2.log") << read_text(dir.path() / "run.log");
  ChildProcess stop(kProgram, {"ctl", "--run", out.string(), "stop"}, kSource, (dir.path() / "ctl.log").string());
  EXPECT_EQ(stop.wait_exit(60.0), std::optional<int>(0)) << read_text(dir.path() / "ctl.log");

  const std::optional<int> code = controller.wait_exit(120.0);
  ASSERT_TRUE(code.has_value()) << "the run never finished";
  EXPECT_EQ(*code, 0) << read_text(dir.path() / "run.log");
  const std::string summary = read_text(out / "summary.json");
  const std::vector<double> mae = trials_column(out / "trials.csv", "mae_rad");
  ASSERT_GE(mae.size(), 4u) << read_text(out / "trials.csv");  // trial 0, the kill, the re-approach, one more
  EXPECT_EQ(json_number(summary, "trials", "totals"), static_cast<double>(mae.size())) << summary;
  EXPECT_EQ(json_number(summary, "stale_episodes"), 1.0) << summary;

  const std::vector<Fault> faults = faults_of(summary);
  ASSERT_EQ(faults.size(), 3u) << summary << read_text(dir.path() / "robot2.log") << read_text(dir.path() / "run.log");
  EXPECT_EQ(faults[0].kind, "stale_state");
  EXPECT_EQ(faults[0].what, "dds hardware: stale state");
  EXPECT_EQ(faults[1].kind, "state_restored");
  ASSERT_GT(faults[1].tick, faults[0].tick);
  // The new robot starts at its own pose: held there, then the start ramp, then control.
  EXPECT_EQ(faults[2].kind, "reapproach");
  EXPECT_GT(faults[2].tick, faults[1].tick);
  // Every tick from the stale one to the restoring one was held.
  EXPECT_EQ(json_number(summary, "stale_ticks", "totals"), static_cast<double>(faults[1].tick - faults[0].tick));

  // Stale exactly stale_after_ticks ticks after the last fresh state: the ticks before the
  // stale one saw that state (the arm moves, so fresh states never repeat every position bit
  // for bit), the tick before them a different one.
  const auto q = positions_by_tick(read_text(out / "telemetry.csv"), false);
  const std::uint64_t stale_tick = faults[0].tick;
  ASSERT_TRUE(q.count(stale_tick - kStaleAfterTicks - 1)) << "telemetry lacks the ticks before the stale one";
  const std::string last_fresh = q.at(stale_tick - kStaleAfterTicks);
  for (std::uint64_t t = stale_tick - kStaleAfterTicks; t < stale_tick; ++t) EXPECT_EQ(q.at(t), last_fresh) << "tick " << t;
  EXPECT_NE(q.at(stale_tick - kStaleAfterTicks - 1), last_fresh);

  // No position command outruns the guard: each joint steps at most 1.5 x its URDF velocity
  // limit (s0..e1 1.5 rad/s, wrist 4 rad/s; the margin trajectories are allowed) per tick, and
  // the hold at the restored state is where that state puts the arm. Columns: tick, time_s,
  // compute_us, then 7 per group: q, qd, effort, q_ref, qd_ref, q_cmd, tau_cmd; cmd_mode.
  const double limit_rad_s[7] = {1.5, 1.5, 1.5, 1.5, 4.0, 4.0, 4.0};
  const auto telemetry = lines_of(read_text(out / "telemetry.csv"));
  std::map<std::uint64_t, std::vector<double>> cmd_q, measured_q;
  for (std::size_t i = 1; i < telemetry.size(); ++i) {
    std::istringstream in(telemetry[i]);
    std::vector<double> cells;
    std::string cell;
    while (std::getline(in, cell, ',')) cells.push_back(cell == "position" ? 1.0 : cell == "torque" ? 2.0 : std::atof(cell.c_str()));
    if (cells.size() < 3 + 7 * 7 + 1) continue;
    const auto tick = static_cast<std::uint64_t>(cells[0]);
    measured_q[tick].assign(cells.begin() + 3, cells.begin() + 10);
    cmd_q[tick].assign(cells.begin() + 3 + 5 * 7, cells.begin() + 3 + 6 * 7);
  }
  std::size_t checked_steps = 0;
  for (const auto& [tick, c] : cmd_q) {
    const auto previous = cmd_q.find(tick - 1);
    if (previous == cmd_q.end() || tick == faults[1].tick) continue;  // the restored hold: checked below
    for (std::size_t j = 0; j < 7; ++j)
      EXPECT_LE(std::abs(c[j] - previous->second[j]), 1.5 * limit_rad_s[j] * kPeriodS + 1e-9) << "tick " << tick << " joint " << j;
    ++checked_steps;
  }
  EXPECT_GT(checked_steps, (mae.size() - 1) * 1000);
  ASSERT_TRUE(measured_q.count(faults[1].tick));
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(cmd_q.at(faults[1].tick)[j], measured_q.at(faults[1].tick)[j]) << j;

  // Control resumed: the last trial tracks within the factory controller's score on the real
  // arm (Table III, 0.077 rad), as an undisturbed run does (test_run_command.cpp).
  EXPECT_LT(mae.back(), 0.077) << read_text(out / "trials.csv");
}

TEST(DdsProgram, NoRobotOnTheDomainIsARecordedFault) {
  TempDir dir;
  const std::string config = dds_config(dir, 182, 0.5);
  const fs::path out = dir.path() / "dds";
  const auto r = purkinje::app::testing::run_program(run_args(config, out, 1, "none"), dir);
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_FALSE(r.err_lines.empty());
  EXPECT_NE(r.err_lines.back().find("no joint state on rt/robot/joint_states (domain 182) within 0.5 s"),
            std::string::npos)
      << joined(r.err_lines);
  const std::string summary = read_text(out / "summary.json");
  EXPECT_NE(summary.find("\"what\": \"no joint state on"), std::string::npos) << summary;
  EXPECT_EQ(json_number(summary, "trials", "totals"), 0.0);
}

// A robot that offers only torque (`modes: [torque]`), its controller's output NaN after 0.2 s:
// the loop's own hold takes over, not the `hold` plugin, and keeps the arm where the fault
// found it. The suppression is fed (the controller carries gravity), so sim-robot adds none:
// a PD of the `hold` gains alone would settle G/kp away, which the test computes at the
// fault's pose and requires to be large, so that the bound tells the two apart.
TEST(DdsProgram, OnATorqueOnlyRobotAFaultHandsTheArmToTheGravityCompensatedHold) {
  TempDir dir;
  std::string text = read_text(dds_config(dir, 183));
  text.replace(text.find("modes: [position, torque]"), 25, "modes: [torque]");
  const std::string config = dir.write("torque-only.yaml", text);
  ChildProcess robot = start_robot(config, dir);
  ASSERT_TRUE(robot.started());
  const fs::path out = dir.path() / "dds";
  const std::string nan_plugin = std::string(PURKINJE_TEST_APP_PLUGIN_DIR) + "/libpurkinje_nan_torque.so";
  const auto r = purkinje::app::testing::run_program(
      "run config/tasks/circle.yaml --controller '" + nan_plugin + "' --trials 1 --hal dds --dds-config '" + config +
          "' --realtime --telemetry all --out '" + out.string() + "'",
      dir);
  ASSERT_EQ(r.exit_code, 0) << joined(r.err_lines) << read_text(dir.path() / "robot.log");
  const std::string summary = read_text(out / "summary.json");
  EXPECT_NE(summary.find("\"fallback\": \"loop-hold\""), std::string::npos) << summary;
  const std::vector<Fault> faults = faults_of(summary);
  ASSERT_EQ(faults.size(), 1u) << summary;
  EXPECT_EQ(faults[0].kind, "non_finite");
  const std::vector<std::string> rows = lines_of(read_text(out / "trials.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].substr(rows[1].rfind(',') + 1), "non_finite>loop-hold") << rows[1];

  const fs::path telemetry = out / "telemetry.csv";
  EXPECT_EQ(csv_column(telemetry, "cmd_mode").back(), "torque");
  purkinje::JointVector at_fault{}, at_end{};
  const char* joints[] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  for (std::size_t j = 0; j < 7; ++j) {
    const std::vector<std::string> q = csv_column(telemetry, std::string("q_") + joints[j]);
    ASSERT_GT(q.size(), faults[0].tick + 500) << "a second of telemetry after the fault";
    at_fault[j] = std::stod(q[faults[0].tick]);
    at_end[j] = std::stod(q.back());
  }
  const purkinje::sim::ArmConfig arm = app::load_arm_config(kSource + "/config/arm/baxter_left.yaml");
  const purkinje::sim::ArmModel model(purkinje::sim::load_arm_chain(arm), arm.s1_assist,
                                      purkinje::sim::arm_friction(arm));
  constexpr double kHoldKpNmPerRad = 30.0;  // the `hold` plugin's default
  const double pd_sag_rad = std::abs(model.holding_torque_nm(at_fault)[1]) / kHoldKpNmPerRad;
  ASSERT_GT(pd_sag_rad, 0.3);
  EXPECT_LT(std::abs(at_end[1] - at_fault[1]), pd_sag_rad / 5.0)
      << "S1 from " << at_fault[1] << " to " << at_end[1] << " rad; the PD alone sags " << pd_sag_rad;
}

TEST(DdsProgram, BadDdsConfigIsOneLineNamingFileLineAndForm) {
  TempDir dir;
  std::string text = read_text(kSource + "/config/dds/robot.yaml");
  text.replace(text.find("# stale_after_ticks: 3"), 22, "stale_after_ticks: 0");
  const std::string config = dir.write("bad.yaml", text);
  int line = 0;
  {
    std::istringstream in(text);
    std::string l;
    for (int n = 1; std::getline(in, l); ++n)
      if (l.rfind("stale_after_ticks: 0", 0) == 0) line = n;
  }
  const auto r = purkinje::app::testing::run_program(
      "run config/tasks/circle.yaml --hal dds --dds-config '" + config + "' --out '" + (dir.path() / "o").string() + "'",
      dir);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines.size(), 1u) << joined(r.err_lines);
  EXPECT_EQ(r.err_lines[0], "purkinje: " + config + ":" + std::to_string(line) +
                                ":20: stale_after_ticks: expected an integer in [1, 100000], got '0'");
}

// The cosine ramp s(t) = (1 - cos(pi t / T)) / 2 peaks at pi d / (2 T): T keeps it at the limit.
TEST(StartApproach, RampReachesTheStartWithoutExceedingTheSpeedLimit) {
  purkinje::JointState from;
  from.dof = 2;
  from.position_rad = {0.0, 1.0};
  const purkinje::JointVector to = {0.5, 0.0};
  const double max_speed_rad_s = 0.5;
  const double ramp_s = app::approach_ramp_s(from, to, max_speed_rad_s);
  EXPECT_DOUBLE_EQ(ramp_s, std::numbers::pi * 1.0 / (2.0 * max_speed_rad_s));

  app::StartApproach approach(to, ramp_s);
  purkinje::ControllerConfig config;
  config.dof = 2;
  approach.configure(config);
  ASSERT_TRUE(approach.activate(from, {}));
  purkinje::UpdateInput input;
  input.period_s = kPeriodS;
  input.state = &from;
  purkinje::JointCommand command, previous;
  ASSERT_TRUE(approach.update(input, previous));
  EXPECT_EQ(previous.position_rad[1], 1.0);  // starts where the arm is
  double fastest_rad_s = 0.0;
  const auto ticks = static_cast<int>(std::ceil(ramp_s / kPeriodS)) + 10;
  for (int i = 0; i < ticks; ++i) {
    ASSERT_TRUE(approach.update(input, command));
    EXPECT_EQ(command.mode, purkinje::CommandMode::kPosition);
    for (std::size_t j = 0; j < 2; ++j)
      fastest_rad_s = std::max(fastest_rad_s, std::abs(command.position_rad[j] - previous.position_rad[j]) / kPeriodS);
    previous = command;
  }
  EXPECT_LE(fastest_rad_s, max_speed_rad_s * (1.0 + 1e-9));
  EXPECT_EQ(command.position_rad[0], 0.5);
  EXPECT_EQ(command.position_rad[1], 0.0);
}

// Two sim-robots on one domain publishing the same joints (the finding: both were accepted,
// jumps of 0.3 rad). The run takes the first robot's state, refuses the second's, stops without
// commanding further (exit 1) and says why in summary.json. The run starts once both robots
// serve the topic (their logs say so): a second robot slow to start on a loaded machine would
// otherwise miss a two-trial run.
TEST(DdsProgram, TwoRobotsOnOneDomainStopTheRunWithTheCause) {
  TempDir dir;
  const std::string config = dds_config(dir, 187);
  ChildProcess first = start_robot(config, dir);
  ChildProcess second(kProgram, {"sim-robot", "--config", config, "--seconds", "300", "--realtime"}, kSource,
                      (dir.path() / "robot2.log").string());
  ASSERT_TRUE(first.started() && second.started());
  const auto serving = [&](const std::string& log) {
    return read_text(dir.path() / log).find("purkinje: sim-robot: domain") != std::string::npos;
  };
  for (int i = 0; i < 1200 && !(serving("robot.log") && serving("robot2.log")); ++i)  // a bound only
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(serving("robot.log") && serving("robot2.log"))
      << read_text(dir.path() / "robot.log") << read_text(dir.path() / "robot2.log");
  const fs::path out = dir.path() / "dds";
  const auto r = purkinje::app::testing::run_program(run_args(config, out, 2, "none"), dir);
  EXPECT_EQ(r.exit_code, 1) << joined(r.err_lines);
  ASSERT_FALSE(r.err_lines.empty());
  EXPECT_NE(r.err_lines.back().find("a second writer publishes the state topic"), std::string::npos) << joined(r.err_lines);
  const std::string summary = read_text(out / "summary.json");
  EXPECT_NE(summary.find("\"kind\": \"stopped\""), std::string::npos) << summary;
  EXPECT_GE(json_number(summary, "rejected_other_writer"), 1.0) << summary;
}

}  // namespace
