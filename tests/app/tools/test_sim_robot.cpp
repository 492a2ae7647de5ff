// `purkinje sim-robot`: the commands it takes, and its gravity compensation as a real Baxter's
// (on torque commands, off while the suppression topic comes), run as a child process over
// Cyclone on loopback. Domains 185 and 186 are this file's.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>

#include "config/dds_config_file.hpp"
#include "dds_program_helpers.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "tools/sim_robot.hpp"

namespace {

using namespace purkinje::app::testing;
namespace app = purkinje::app;
namespace hal = purkinje::hal;

hal::DdsConfig left_arm() { return app::load_dds_file(kSource + "/config/dds/robot.yaml").dds; }

TEST(SimRobotCommand, JointsAreMatchedByNameAndModesByTheMap) {
  const hal::DdsConfig config = left_arm();
  hal::JointCommandMessage m;
  m.mode = 3;  // TORQUE_MODE
  // Reversed, plus a joint of the other arm, which is ignored.
  for (std::size_t j = config.joint_names.size(); j-- > 0;) {
    m.names.push_back(config.joint_names[j]);
    m.command.push_back(static_cast<double>(j) + 0.5);
  }
  m.names.push_back("right_s0");
  m.command.push_back(99.0);
  const std::optional<purkinje::JointCommand> c = app::to_joint_command(m, config);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->mode, purkinje::CommandMode::kTorque);
  ASSERT_EQ(c->dof, config.joint_names.size());
  for (std::size_t j = 0; j < c->dof; ++j) EXPECT_EQ(c->torque_nm[j], static_cast<double>(j) + 0.5);

  m.mode = 1;  // POSITION_MODE
  ASSERT_TRUE(app::to_joint_command(m, config).has_value());
  EXPECT_EQ(app::to_joint_command(m, config)->position_rad[0], 0.5);
}

TEST(SimRobotCommand, WhatTheRobotDoesNotTakeIsRejected) {
  const hal::DdsConfig config = left_arm();
  hal::JointCommandMessage good;
  good.mode = 1;
  good.names = config.joint_names;
  good.command.assign(config.joint_names.size(), 0.1);
  ASSERT_TRUE(app::to_joint_command(good, config).has_value());

  hal::JointCommandMessage m = good;
  m.mode = 2;  // VELOCITY_MODE: not simulated
  EXPECT_FALSE(app::to_joint_command(m, config).has_value());
  m = good;
  m.mode = 4;  // RAW_POSITION_MODE
  EXPECT_FALSE(app::to_joint_command(m, config).has_value());
  m = good;
  m.names.pop_back();
  m.command.pop_back();  // a configured joint missing
  EXPECT_FALSE(app::to_joint_command(m, config).has_value());
  m = good;
  m.command.pop_back();  // sizes differ
  EXPECT_FALSE(app::to_joint_command(m, config).has_value());
  m = good;
  m.command[2] = std::nan("");
  EXPECT_FALSE(app::to_joint_command(m, config).has_value());
  hal::DdsConfig torque_only = config;
  torque_only.modes = {purkinje::CommandMode::kTorque};
  EXPECT_FALSE(app::to_joint_command(good, torque_only).has_value());
}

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

}  // namespace
