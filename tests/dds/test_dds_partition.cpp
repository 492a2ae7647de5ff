// A partition of our own: a robot endpoint in another partition of the same domain is not
// heard, one in ours is; a wildcard, which would match other partitions, is refused.
#include <gtest/gtest.h>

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

TEST(DdsPartition, OnlyTheSamePartitionIsHeard) {
  DdsConfig ours = baxter_left_arm(172);
  ours.partition = "purkinje_cell_a";
  DdsConfig theirs = ours;
  theirs.partition = "purkinje_cell_b";
  DdsHardware hardware(ours);
  DdsRobotEndpoint stranger(theirs);
  DdsRobotEndpoint robot(ours);
  ASSERT_TRUE(hardware.wait_for_peer(5.0));
  ASSERT_TRUE(robot.wait_for_peer(5.0));

  // Cyclone delivers to local readers inside write(): had the stranger matched, its sample
  // would be judged before the robot's.
  stranger.publish(joint_state_message(theirs, 5));
  robot.publish(joint_state_message(ours, 6));
  ASSERT_TRUE(eventually([&] { return hardware.counters().accepted == 1; }));
  JointState state;
  ASSERT_TRUE(hardware.read(state));
  EXPECT_EQ(state.stamp_s, 6.0);
  const hal::DdsCounters c = hardware.counters();
  EXPECT_EQ(c.rejected_old_stamp + c.rejected_size + c.rejected_missing_joint + c.rejected_non_finite, 0u);
  // And the command reaches our robot only.
  JointCommand command;
  command.mode = CommandMode::kTorque;
  command.dof = 7;
  command.torque_nm.fill(1.0);
  ASSERT_TRUE(hardware.write(command));
  hal::ReceivedCommand received;
  ASSERT_TRUE(eventually([&] { return robot.latest_command(received); }));
  EXPECT_FALSE(stranger.latest_command(received));
}

TEST(DdsPartition, WildcardsAreRefusedWithTheField) {
  DdsConfig config = baxter_left_arm(173);
  config.partition = "purkinje*";
  try {
    hal::validate(config);
    FAIL() << "no error";
  } catch (const purkinje::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "dds config: partition: expected a partition name without wildcards (* ? [ ] \\ would match other "
              "partitions), got 'purkinje*'");
  }
}

}  // namespace
}  // namespace purkinje::test
