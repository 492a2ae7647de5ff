// read() and write() on the RT thread allocate nothing: fresh, not fresh, stale, and a
// command pushed into the ring.
#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "dds_fixture.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "purkinje/hal/dds_robot_endpoint.hpp"

namespace purkinje::test {
namespace {

TEST(DdsRtAllocation, ReadAndWriteAllocateNothing) {
  const hal::DdsConfig config = baxter_left_arm(160);
  hal::DdsHardware hardware(config);
  hal::DdsRobotEndpoint robot(config);
  ASSERT_TRUE(hardware.wait_for_peer(5.0));
  robot.publish(joint_state_message(config, 1));
  ASSERT_TRUE(hardware.wait_for_state(5.0));

  JointState state;
  JointCommand command;
  command.mode = CommandMode::kTorque;
  command.dof = 7;
  command.torque_nm[0] = 100.0;  // clamped on the way
  std::uint64_t allocations = 0;
  Status last;
  {
    AllocationGuard guard;
    for (int tick = 0; tick < 10; ++tick) {
      last = hardware.read(state);  // fresh, then not fresh, then stale
      (void)hardware.write(command);
    }
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(last.is_stale());
  EXPECT_STREQ(last.message, hal::DdsHardware::kStaleStateMessage);
}

}  // namespace
}  // namespace purkinje::test
