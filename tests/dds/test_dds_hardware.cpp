// DdsHardware against a DdsRobotEndpoint in the same process (Cyclone's local delivery):
// name matching, rejection of bad samples, stale detection and recovery, the command path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dds_fixture.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "purkinje/hal/dds_robot_endpoint.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::test {
namespace {

using hal::DdsConfig;
using hal::DdsHardware;
using hal::DdsRobotEndpoint;
using hal::JointStateMessage;

struct Pair {
  explicit Pair(const DdsConfig& config) : hardware(config), robot(config) {
    EXPECT_TRUE(hardware.wait_for_peer(5.0));
    EXPECT_TRUE(robot.wait_for_peer(5.0));
  }
  // Publishes and waits until the reader thread has judged the sample.
  void publish_and_judge(const JointStateMessage& message) {
    const auto judged = [this] {
      const hal::DdsCounters c = hardware.counters();
      return c.accepted + c.rejected_size + c.rejected_missing_joint + c.rejected_non_finite + c.rejected_old_stamp;
    };
    const std::uint64_t before = judged();
    robot.publish(message);
    ASSERT_TRUE(eventually([&] { return judged() > before; }));
  }
  DdsHardware hardware;
  DdsRobotEndpoint robot;
};

TEST(DdsHardware, MatchesJointsByNameNotPosition) {
  const DdsConfig config = baxter_left_arm(150);
  Pair pair(config);
  // Baxter publishes every joint of the robot in one message, in its own order.
  JointStateMessage wire = joint_state_message(config, 1);
  std::reverse(wire.name.begin(), wire.name.end());
  std::reverse(wire.position.begin(), wire.position.end());
  std::reverse(wire.velocity.begin(), wire.velocity.end());
  std::reverse(wire.effort.begin(), wire.effort.end());
  std::rotate(wire.name.begin(), wire.name.begin() + 3, wire.name.end());
  std::rotate(wire.position.begin(), wire.position.begin() + 3, wire.position.end());
  std::rotate(wire.velocity.begin(), wire.velocity.begin() + 3, wire.velocity.end());
  std::rotate(wire.effort.begin(), wire.effort.begin() + 3, wire.effort.end());
  wire.name.insert(wire.name.begin() + 2, "head_pan");
  wire.position.insert(wire.position.begin() + 2, 99.0);
  wire.velocity.insert(wire.velocity.begin() + 2, 99.0);
  wire.effort.insert(wire.effort.begin() + 2, 99.0);
  pair.publish_and_judge(wire);

  JointState state;
  ASSERT_TRUE(pair.hardware.read(state)) << "sample rejected";
  ASSERT_EQ(state.dof, 7u);
  for (std::size_t j = 0; j < state.dof; ++j) {
    EXPECT_EQ(state.position_rad[j], static_cast<double>(j) + 0.125) << config.joint_names[j];
    EXPECT_EQ(state.velocity_rad_s[j], -static_cast<double>(j)) << config.joint_names[j];
    EXPECT_EQ(state.effort_nm[j], 2.0 * static_cast<double>(j)) << config.joint_names[j];
  }
  EXPECT_EQ(state.stamp_s, 1.0);
  EXPECT_EQ(pair.hardware.counters().unknown_names, 1u);
  EXPECT_EQ(pair.hardware.counters().accepted, 1u);
}

TEST(DdsHardware, RejectsMalformedSamplesAndKeepsTheLastGoodState) {
  const DdsConfig config = baxter_left_arm(151);
  Pair pair(config);
  JointState state;
  const Status none = pair.hardware.read(state);
  EXPECT_TRUE(none.is_stale());
  EXPECT_STREQ(none.message, DdsHardware::kNoStateMessage);

  pair.publish_and_judge(joint_state_message(config, 10));
  ASSERT_TRUE(pair.hardware.read(state));

  JointStateMessage short_effort = joint_state_message(config, 11);
  short_effort.effort.pop_back();
  pair.publish_and_judge(short_effort);

  JointStateMessage missing = joint_state_message(config, 12);
  missing.name[4] = "right_w0";  // left_w0 absent, and an unknown name
  pair.publish_and_judge(missing);

  JointStateMessage not_a_number = joint_state_message(config, 13);
  not_a_number.velocity[3] = std::numeric_limits<double>::quiet_NaN();
  pair.publish_and_judge(not_a_number);

  JointStateMessage older = joint_state_message(config, 9);
  pair.publish_and_judge(older);
  JointStateMessage same_stamp = joint_state_message(config, 10);
  pair.publish_and_judge(same_stamp);

  const hal::DdsCounters c = pair.hardware.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.rejected_size, 1u);
  EXPECT_EQ(c.rejected_missing_joint, 1u);
  EXPECT_EQ(c.unknown_names, 1u);
  EXPECT_EQ(c.rejected_non_finite, 1u);
  EXPECT_EQ(c.rejected_old_stamp, 2u);
  // Nothing fresh arrived: the first read after the good sample sees no new value.
  JointState after;
  ASSERT_TRUE(pair.hardware.read(after));
  EXPECT_EQ(after.stamp_s, 10.0);
  EXPECT_EQ(after.velocity_rad_s[3], -3.0);
}

TEST(DdsHardware, ReportsStaleStateAfterTheConfiguredTicksAndRecovers) {
  DdsConfig config = baxter_left_arm(152);
  config.stale_after_ticks = 3;
  Pair pair(config);
  pair.publish_and_judge(joint_state_message(config, 1));

  JointState state;
  ASSERT_TRUE(pair.hardware.read(state));  // fresh
  ASSERT_TRUE(pair.hardware.read(state));  // 1 tick without a fresh sample
  ASSERT_TRUE(pair.hardware.read(state));  // 2
  const Status stale = pair.hardware.read(state);  // 3: stale
  EXPECT_TRUE(stale.is_stale());
  EXPECT_STREQ(stale.message, DdsHardware::kStaleStateMessage);
  EXPECT_EQ(state.stamp_s, 1.0);  // last good values kept
  EXPECT_EQ(state.position_rad[6], 6.125);
  EXPECT_FALSE(pair.hardware.read(state));

  JointStateMessage returned = joint_state_message(config, 2);
  returned.position[6] = -1.0;
  pair.publish_and_judge(returned);
  ASSERT_TRUE(pair.hardware.read(state));
  EXPECT_EQ(state.stamp_s, 2.0);
  EXPECT_EQ(state.position_rad[6], -1.0);

  const hal::DdsCounters c = pair.hardware.counters();
  EXPECT_EQ(c.stale_reads, 2u);
  EXPECT_EQ(c.stale_episodes, 1u);
}

TEST(DdsHardware, PublishesCommandsWithConfiguredNamesAndModes) {
  const DdsConfig config = baxter_left_arm(153);
  Pair pair(config);

  JointCommand torque;
  torque.mode = CommandMode::kTorque;
  torque.dof = 7;
  torque.torque_nm = {1.0, -2.0, 3.0, -4.0, 20.0, -20.0, 0.5};  // w0, w1 beyond their 15 N m
  ASSERT_TRUE(pair.hardware.write(torque));
  hal::ReceivedCommand received;
  ASSERT_TRUE(pair.robot.wait_for_command(0, 5.0, received));
  EXPECT_EQ(received.message.mode, hal::baxter_mode::kTorque);
  EXPECT_EQ(received.message.names, config.joint_names);
  EXPECT_EQ(received.message.command, (std::vector<double>{1.0, -2.0, 3.0, -4.0, 15.0, -15.0, 0.5}));

  JointCommand position;
  position.mode = CommandMode::kPosition;
  position.dof = 7;
  position.position_rad = {0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0};
  ASSERT_TRUE(pair.hardware.write(position));
  ASSERT_TRUE(pair.robot.wait_for_command(received.count, 5.0, received));
  EXPECT_EQ(received.message.mode, hal::baxter_mode::kPosition);
  EXPECT_EQ(received.message.command, (std::vector<double>{0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0}));
  // Local delivery reaches the robot inside dds_write, before the publisher counts it.
  EXPECT_TRUE(eventually([&] { return pair.hardware.counters().commands_published == 2; }));
}

TEST(DdsHardware, RefusesCommandsItCannotSend) {
  DdsConfig config = baxter_left_arm(154);
  config.modes = {CommandMode::kTorque};
  DdsHardware hardware(config);
  EXPECT_FALSE(hardware.supports(CommandMode::kPosition));
  JointCommand command;
  command.mode = CommandMode::kPosition;
  command.dof = 7;
  EXPECT_FALSE(hardware.write(command));
  command.mode = CommandMode::kTorque;
  command.dof = 6;
  EXPECT_FALSE(hardware.write(command));
  command.dof = 7;
  command.torque_nm[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(hardware.write(command));
  command.mode = CommandMode::kNone;
  EXPECT_TRUE(hardware.write(command));  // nothing to send
  EXPECT_FALSE(hardware.steps_time());
}

TEST(DdsConfig, BadFieldsAreNamed) {
  const auto message_of = [](const DdsConfig& config) {
    try {
      hal::validate(config);
    } catch (const purkinje::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  DdsConfig config = baxter_left_arm(155);
  EXPECT_EQ(message_of(config), "");
  DdsConfig c = config;
  c.joint_names.clear();
  EXPECT_NE(message_of(c).find("dds config: joint_names: expected 1..8 names"), std::string::npos) << message_of(c);
  c = config;
  c.joint_names[3] = "left_s0";
  EXPECT_NE(message_of(c).find("joint_names[3]: expected a unique name"), std::string::npos) << message_of(c);
  c = config;
  c.effort_limit_nm[5] = 0.0;
  EXPECT_NE(message_of(c).find("effort_limit_nm[5]"), std::string::npos) << message_of(c);
  c = config;
  c.stale_after_ticks = 0;
  EXPECT_NE(message_of(c).find("stale_after_ticks"), std::string::npos) << message_of(c);
  c = config;
  c.state_topic.clear();
  EXPECT_NE(message_of(c).find("state_topic"), std::string::npos) << message_of(c);
  c = config;
  c.domain_id = 300;
  EXPECT_NE(message_of(c).find("domain_id"), std::string::npos) << message_of(c);
  EXPECT_THROW(DdsHardware{c}, purkinje::ConfigError);
}

}  // namespace
}  // namespace purkinje::test
