// sim-robot and the DDS file as a real Baxter makes them: its gravity compensation and the
// suppression topic, the full joint list, a 100 Hz state and the stale rule that follows it,
// the domain from ROS_DOMAIN_ID. Domains 185 and 186 are this file's.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "config_error.hpp"
#include "dds_config_file.hpp"
#include "dds_program_helpers.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "sim_robot_state.hpp"

namespace {

using namespace purkinje::app::testing;
namespace app = purkinje::app;
namespace hal = purkinje::hal;

// sim-robot as Baxter: its own gravity and S1-spring compensation on torque commands, off
// while std_msgs/Empty comes faster than 5 Hz. Zero torque then holds the arm (compensated)
// or lets it fall (suppressed): S1 carries about 50 N m of the arm's weight at the start
// pose, so uncompensated it falls (0.17-0.20 rad in a second, measured), and compensated it
// stays within 0.01 rad (the model torque holds the series spring's deflection).
// Streams zero torque for `seconds`, or until S1 moved more than `stop_at_rad`; returns how far
// it moved. A loaded machine may stall the stream past the robot's 0.2 s timeout (it then
// holds position), so a fall is waited for, not timed.
double s1_under_zero_torque(const std::string& config_path, bool suppress, double seconds, double stop_at_rad) {
  hal::DdsConfig config = app::load_dds_file(config_path).dds;
  config.suppress_gravity_compensation = suppress;
  config.live_topic_prefix.clear();
  hal::DdsHardware hardware(config);
  if (!hardware.wait_for_peer(30.0) || !hardware.wait_for_state(30.0)) return std::nan("");
  purkinje::JointState state;
  hardware.read(state);
  const double start = state.position_rad[1];
  purkinje::JointCommand zero;
  zero.mode = purkinje::CommandMode::kTorque;
  zero.dof = 7;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  double moved = 0.0;
  while (std::chrono::steady_clock::now() < until && std::abs(moved) <= stop_at_rad) {
    hardware.write(zero);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    hardware.read(state);
    moved = state.position_rad[1] - start;
  }
  return moved;
}

TEST(SimRobotGravity, ZeroTorqueHoldsWhileCompensatedAndFallsWhileSuppressed) {
  TempDir dir;
  const std::string config = dds_config(dir, 186);
  ChildProcess robot = start_robot(config, dir);
  ASSERT_TRUE(robot.started());
  const double compensated_rad = s1_under_zero_torque(config, false, 1.0, 1.0);
  ASSERT_FALSE(std::isnan(compensated_rad)) << read_text(dir.path() / "robot.log");
  EXPECT_LT(std::abs(compensated_rad), 0.01);
  // The robot holds position 0.2 s after the last command: let it settle back before phase 2.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double suppressed_rad = s1_under_zero_torque(config, true, 20.0, 0.05);
  std::fprintf(stderr, "s1 moved %.4f rad compensated, %.4f rad suppressed\n", compensated_rad, suppressed_rad);
  EXPECT_GT(std::abs(suppressed_rad), 0.05) << read_text(dir.path() / "robot.log");
  robot.signal(SIGTERM);
  ASSERT_TRUE(robot.wait_exit(30.0).has_value());
  const std::string log = read_text(dir.path() / "robot.log");
  EXPECT_NE(log.find("gravity compensation suppressed"), std::string::npos) << log;
  EXPECT_NE(log.find("1 gravity suppressions"), std::string::npos) << log;
}

// The control: the same zero torque on a robot without compensation (`gravity_compensation:
// false`, the paper's simulation) falls as the suppressed one did.
TEST(SimRobotGravity, WithoutTheRobotsCompensationZeroTorqueFalls) {
  TempDir dir;
  std::string text = read_text(dds_config(dir, 185));
  text.replace(text.find("sim_robot:\n"), 11, "sim_robot:\n  gravity_compensation: false\n");
  const std::string config = dir.write("robot.yaml", text);
  ChildProcess robot = start_robot(config, dir);
  ASSERT_TRUE(robot.started());
  const double fallen_rad = s1_under_zero_torque(config, false, 20.0, 0.05);
  EXPECT_GT(std::abs(fallen_rad), 0.05) << read_text(dir.path() / "robot.log");
}

TEST(SimRobotGravity, CompensationIsBackWithinBaxtersWindowWhenSuppressionStops) {
  app::GravityCompensationSwitch on(true);
  bool changed = false;
  EXPECT_TRUE(on.update(false, changed));
  EXPECT_FALSE(changed);
  EXPECT_FALSE(on.update(true, changed));
  EXPECT_TRUE(changed);
  EXPECT_TRUE(on.update(false, changed));  // no suppression within kWindowS (0.2 s): back on
  EXPECT_TRUE(changed);
  EXPECT_EQ(on.suppressions(), 1u);
  app::GravityCompensationSwitch off(false);
  EXPECT_FALSE(off.update(false, changed));
}

// Baxter's joint_states: head, both arms and grippers in one message; the arm's joints carry
// the measured state, the others stand at zero.
TEST(SimRobotState, PublishesTheFullJointListWithTheArmsJointsMeasured) {
  const app::DdsFile f = app::load_dds_file(kSource + "/config/dds/baxter.yaml");
  ASSERT_GT(f.sim_robot.published_joints.size(), 14u);
  purkinje::JointState state;
  state.dof = 7;
  for (std::size_t j = 0; j < 7; ++j) state.position_rad[j] = 0.1 * static_cast<double>(j + 1);
  const hal::JointStateMessage m = app::robot_state_message(state, f.dds.joint_names, f.sim_robot.published_joints, 12.5);
  EXPECT_EQ(m.name, f.sim_robot.published_joints);
  EXPECT_EQ(m.stamp_sec, 12);
  EXPECT_EQ(m.stamp_nanosec, 500'000'000u);
  for (std::size_t i = 0; i < m.name.size(); ++i) {
    const auto at = std::find(f.dds.joint_names.begin(), f.dds.joint_names.end(), m.name[i]);
    const double expected = at == f.dds.joint_names.end() ? 0.0 : 0.1 * static_cast<double>(at - f.dds.joint_names.begin() + 1);
    EXPECT_EQ(m.position[i], expected) << m.name[i];
  }
  EXPECT_EQ(f.dds.state_rate_hz, 100.0);
}

// 100 Hz state into a 500 Hz loop: 5 ticks between two states. The default stale rule is three
// state periods (15 ticks); fewer than 6 would trip between every two states and is refused.
TEST(DdsConfigFile, StaleAfterTicksFollowsTheStateRateAndARuleThatWouldTripIsRefused) {
  TempDir dir;
  app::DdsFile f = app::load_dds_file(kSource + "/config/dds/baxter.yaml");
  app::fit_to_loop(f, 500.0, false);
  EXPECT_EQ(f.dds.stale_after_ticks, 15u);
  EXPECT_TRUE(f.dds.suppress_gravity_compensation);  // the arm file leaves gravity to the controller
  app::fit_to_loop(f, 500.0, true);
  EXPECT_FALSE(f.dds.suppress_gravity_compensation);

  const std::string base = read_text(kSource + "/config/dds/baxter.yaml");
  const std::string five = dir.write("five.yaml", base + "stale_after_ticks: 5\n");
  app::DdsFile g = app::load_dds_file(five);
  try {
    app::fit_to_loop(g, 500.0, false);
    FAIL() << "a stale rule shorter than a state period was accepted";
  } catch (const app::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(five + ":"), std::string::npos) << what;
    EXPECT_NE(what.find("stale_after_ticks: expected at least 6"), std::string::npos) << what;
  }
  app::DdsFile six = app::load_dds_file(dir.write("six.yaml", base + "stale_after_ticks: 6\n"));
  app::fit_to_loop(six, 500.0, false);
  EXPECT_EQ(six.dds.stale_after_ticks, 6u);
}

// The config key wins over ROS_DOMAIN_ID; without it the variable is used, as rmw does.
TEST(DdsConfigFile, DomainComesFromTheKeyElseRosDomainId) {
  TempDir dir;
  const std::string base = read_text(kSource + "/config/dds/robot.yaml");
  const std::string keyed = dir.write("keyed.yaml", base + "domain_id: 17\n");
  setenv("ROS_DOMAIN_ID", "42", 1);
  const app::DdsFile from_env = app::load_dds_file(kSource + "/config/dds/robot.yaml");
  const app::DdsFile from_key = app::load_dds_file(keyed);
  setenv("ROS_DOMAIN_ID", "300", 1);
  EXPECT_THROW(app::load_dds_file(kSource + "/config/dds/robot.yaml"), app::ConfigError);
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(from_env.dds.domain_id, 42u);
  EXPECT_EQ(from_env.domain_source, "ROS_DOMAIN_ID");
  EXPECT_EQ(from_key.dds.domain_id, 17u);
  EXPECT_EQ(from_key.domain_source, "config");
  EXPECT_EQ(app::load_dds_file(kSource + "/config/dds/robot.yaml").dds.domain_id, 0u);
}

}  // namespace
