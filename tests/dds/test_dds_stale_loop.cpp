// The loop over the DDS backend when the robot goes quiet: no state yet, then state, then
// none for stale_after_ticks reads, then state again. The loop holds (the robot sees the
// hold on the wire), holds the returned pose until told to resume, and never stops.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dds_fixture.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "purkinje/hal/dds_robot_endpoint.hpp"
#include "purkinje/loop/control_loop.hpp"

namespace purkinje::test {
namespace {

using hal::DdsConfig;
using hal::DdsHardware;
using hal::DdsRobotEndpoint;

// 1 N m on every joint; counts activations.
class OneNm final : public Controller {
 public:
  const char* name() const noexcept override { return "one_nm"; }
  CommandMode claimed_interface() const noexcept override { return CommandMode::kTorque; }
  void configure(const ControllerConfig&) override {}
  Status activate(const JointState& state, const JointCommand&) noexcept override {
    ++activations;
    activated_at_stamp_s = state.stamp_s;
    return Status::ok();
  }
  Status update(const UpdateInput& in, JointCommand& cmd) noexcept override {
    cmd.mode = CommandMode::kTorque;
    cmd.dof = in.state->dof;
    cmd.torque_nm.fill(0.0);
    for (std::size_t j = 0; j < cmd.dof; ++j) cmd.torque_nm[j] = 1.0;
    return Status::ok();
  }
  void deactivate() noexcept override { ++deactivations; }
  void cleanup() override {}

  int activations = 0;
  int deactivations = 0;
  double activated_at_stamp_s = -1.0;
};

// Waits until the robot's latest command carries `mode` (older ones may be superseded).
bool robot_sees_mode(const DdsRobotEndpoint& robot, std::int32_t mode, hal::ReceivedCommand& out) {
  return eventually([&] { return robot.latest_command(out) && out.message.mode == mode; });
}

// Both sides on `domain`, stale after 3 reads, the loop driving OneNm.
struct LoopOverDds {
  explicit LoopOverDds(std::uint32_t domain)
      : config([domain] {
          DdsConfig c = baxter_left_arm(domain);
          c.stale_after_ticks = 3;
          return c;
        }()),
        hardware(config),
        robot(config) {}
  bool ready() {
    return hardware.wait_for_peer(5.0) && robot.wait_for_peer(5.0) && loop.set_controller(&controller);
  }
  DdsConfig config;
  DdsHardware hardware;
  DdsRobotEndpoint robot;
  OneNm controller;
  // Overrun faults off: a loaded CI machine must not hand the controller over mid-test.
  ControlLoop loop{hardware, {500.0, ClockMode::kWallClock, 0}};
};

TEST(DdsStaleLoop, HoldsOnTheWireWhileStaleThenHoldsTheReturnedPoseUntilResumed) {
  LoopOverDds s(162);  // 160 is dds.alloc's
  ASSERT_TRUE(s.ready());
  auto& [config, hardware, robot, controller, loop] = s;

  // No state yet: the loop holds by sending nothing.
  ASSERT_TRUE(loop.run_ticks(2));
  EXPECT_TRUE(loop.state_stale());
  EXPECT_EQ(controller.activations, 0);
  hal::ReceivedCommand received;
  EXPECT_FALSE(robot.latest_command(received));

  robot.publish(joint_state_message(config, 1));
  ASSERT_TRUE(eventually([&] { return hardware.counters().accepted == 1; }));
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_FALSE(loop.state_stale());
  EXPECT_EQ(controller.activations, 1);
  EXPECT_EQ(controller.activated_at_stamp_s, 1.0);
  ASSERT_TRUE(robot_sees_mode(robot, hal::baxter_mode::kTorque, received));
  EXPECT_EQ(received.message.command, std::vector<double>(7, 1.0));

  // Two reads without a fresh sample are tolerated; the third is stale.
  ASSERT_TRUE(loop.run_ticks(2));
  EXPECT_FALSE(loop.state_stale());
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_TRUE(loop.state_stale());
  EXPECT_EQ(controller.deactivations, 1);
  // The hold reaches the robot as a position command at the last good position, j + 0.125.
  ASSERT_TRUE(robot_sees_mode(robot, hal::baxter_mode::kPosition, received));
  ASSERT_EQ(received.message.command.size(), 7u);
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(received.message.command[j], static_cast<double>(j) + 0.125) << j;
  EXPECT_EQ(received.message.names, config.joint_names);

  // State returns with the arm 0.5 rad further on every joint (a robot restarted or moved by
  // hand): the loop holds there, on the wire, and the controller waits until told.
  hal::JointStateMessage moved = joint_state_message(config, 2);
  for (double& q : moved.position) q += 0.5;
  robot.publish(moved);
  ASSERT_TRUE(eventually([&] { return hardware.counters().accepted == 2; }));
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_FALSE(loop.state_stale());
  EXPECT_TRUE(loop.awaiting_resume());
  EXPECT_EQ(controller.activations, 1);
  ASSERT_TRUE(eventually([&] {
    return robot.latest_command(received) && received.message.mode == hal::baxter_mode::kPosition &&
           received.message.command.size() == 7 && received.message.command[0] == 0.625;
  }));
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(received.message.command[j], static_cast<double>(j) + 0.625) << j;

  ASSERT_TRUE(loop.set_controller(&controller));
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_EQ(controller.activations, 2);
  EXPECT_EQ(controller.activated_at_stamp_s, 2.0);  // re-activated from the returned state
  ASSERT_TRUE(robot_sees_mode(robot, hal::baxter_mode::kTorque, received));

  EXPECT_EQ(loop.ticks_done(), 8u);
  EXPECT_EQ(loop.stale_ticks(), 3u);
  std::vector<SwitchEvent> events;
  SwitchEvent e;
  while (loop.pop_event(e)) events.push_back(e);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].kind, SwitchKind::kStaleState);
  EXPECT_STREQ(events[0].detail, DdsHardware::kNoStateMessage);
  EXPECT_EQ(events[1].kind, SwitchKind::kStateRestored);
  EXPECT_EQ(events[1].tick, 2u);
  EXPECT_EQ(events[2].kind, SwitchKind::kStaleState);
  EXPECT_EQ(events[2].tick, 5u);
  EXPECT_STREQ(events[2].detail, DdsHardware::kStaleStateMessage);
  EXPECT_EQ(events[3].kind, SwitchKind::kStateRestored);
  EXPECT_EQ(events[3].tick, 6u);
}

// The robot keeps talking, but only nonsense: NaN, short arrays, a missing joint, old stamps,
// a malformed stamp.
// Each sample is dropped and counted, the loop goes stale after stale_after_ticks reads and
// holds the last good position; nothing it sends carries a NaN.
TEST(DdsStaleLoop, BadSamplesAreDroppedCountedAndTheLoopHolds) {
  LoopOverDds s(161);
  ASSERT_TRUE(s.ready());
  auto& [config, hardware, robot, controller, loop] = s;

  robot.publish(joint_state_message(config, 10));
  ASSERT_TRUE(eventually([&] { return hardware.counters().accepted == 1; }));
  ASSERT_TRUE(loop.run_ticks(1));
  ASSERT_FALSE(loop.state_stale());

  std::vector<hal::JointStateMessage> bad(7, joint_state_message(config, 11));
  bad[0].position[2] = std::numeric_limits<double>::quiet_NaN();
  bad[1].velocity.pop_back();
  bad[2].name[6] = "right_w2";  // left_w2 missing
  bad[3] = joint_state_message(config, 9);   // older than the last good one
  bad[4] = joint_state_message(config, 10);  // the same stamp again
  bad[5].effort[0] = -std::numeric_limits<double>::infinity();
  bad[6].stamp_nanosec = 1'000'000'000;  // not a builtin_interfaces/Time (nanosec < 1e9)
  const auto judged = [&] {
    const hal::DdsCounters c = hardware.counters();
    return c.accepted + c.rejected_size + c.rejected_missing_joint + c.rejected_non_finite + c.rejected_old_stamp;
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::uint64_t before = judged();
    robot.publish(bad[i]);
    ASSERT_TRUE(eventually([&] { return judged() > before; })) << i;
    ASSERT_TRUE(loop.run_ticks(1));
    EXPECT_EQ(loop.state_stale(), i + 1 >= config.stale_after_ticks) << i;
  }
  const hal::DdsCounters c = hardware.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.rejected_non_finite, 2u);
  EXPECT_EQ(c.rejected_size, 2u);
  EXPECT_EQ(c.rejected_missing_joint, 1u);
  EXPECT_EQ(c.unknown_names, 1u);
  EXPECT_EQ(c.rejected_old_stamp, 2u);
  EXPECT_EQ(controller.deactivations, 1);

  // The hold: a position command at the last good position (j + 0.125), every value finite.
  hal::ReceivedCommand received;
  ASSERT_TRUE(robot_sees_mode(robot, hal::baxter_mode::kPosition, received));
  ASSERT_EQ(received.message.command.size(), 7u);
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_TRUE(std::isfinite(received.message.command[j])) << j;
    EXPECT_EQ(received.message.command[j], static_cast<double>(j) + 0.125) << j;
  }
}

// The fallback over the wire: a torque controller whose output turns NaN. With no fallback
// controller and the hold fallback on (the run's default on a position-capable arm), the robot
// receives POSITION at the pose measured in the faulting tick, and Baxter's gravity
// compensation, suppressed while torque flowed, is no longer suppressed: the arm stays up.
TEST(DdsStaleLoop, AFaultHoldsTheMeasuredPoseInPositionModeAndLetsBaxtersCompensationBack) {
  class NanAfter final : public Controller {
   public:
    const char* name() const noexcept override { return "nan_after"; }
    CommandMode claimed_interface() const noexcept override { return CommandMode::kTorque; }
    void configure(const ControllerConfig&) override {}
    Status activate(const JointState&, const JointCommand&) noexcept override { return Status::ok(); }
    Status update(const UpdateInput& in, JointCommand& cmd) noexcept override {
      cmd.mode = CommandMode::kTorque;
      cmd.dof = in.state->dof;
      cmd.torque_nm.fill(0.0);
      if (++updates > 200) cmd.torque_nm[2] = std::numeric_limits<double>::quiet_NaN();
      return Status::ok();
    }
    void deactivate() noexcept override {}
    void cleanup() override {}
    int updates = 0;
  } nan;
  DdsConfig config = baxter_left_arm(163);
  config.stale_after_ticks = 250;  // a loaded machine's stalls are not what this test is about
  config.suppress_gravity_compensation = true;
  DdsHardware hardware(config);
  DdsRobotEndpoint robot(config);
  ASSERT_TRUE(hardware.wait_for_peer(10.0) && robot.wait_for_peer(10.0));
  robot.publish(joint_state_message(config, 1));
  ASSERT_TRUE(eventually([&] { return hardware.counters().accepted == 1; }));
  ControlLoop loop{hardware, {500.0, ClockMode::kWallClock, 0}};
  ASSERT_TRUE(loop.set_hold_fallback(true));
  ASSERT_TRUE(loop.set_controller(&nan));
  ASSERT_TRUE(loop.run_ticks(200));  // 0.4 s of torque: suppression sent at 10 Hz
  ASSERT_TRUE(eventually([&] { return robot.gravity_suppressed(0.2); }));
  const Status status = loop.run_ticks(150);  // the fault at the 201st update; the run goes on
  ASSERT_TRUE(status) << status.message;
  EXPECT_EQ(loop.active_controller(), nullptr);
  hal::ReceivedCommand received;
  ASSERT_TRUE(robot_sees_mode(robot, hal::baxter_mode::kPosition, received));
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(received.message.command[j], static_cast<double>(j) + 0.125) << j;
  // Baxter's 5 Hz rule: no suppression for 0.2 s and its compensation is back.
  ASSERT_TRUE(eventually([&] { return !robot.gravity_suppressed(0.2); }));
  SwitchEvent e;
  ASSERT_TRUE(loop.pop_event(e));
  EXPECT_EQ(e.kind, SwitchKind::kNonFinite);
  EXPECT_STREQ(e.to, kLoopHoldName);
}

}  // namespace
}  // namespace purkinje::test
