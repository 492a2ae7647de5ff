// Faults of the loop's own making or the HAL's, not the controller's output: stale state
// (hold, then resume bumplessly) and a controller too slow for the period (overrun fault).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "switch_test_controllers.hpp"
#include "two_joint_mock.hpp"

namespace purkinje {
namespace {

using test::ConstantTorque;

using test::at;
using test::kEffortLimitNm;
using test::kPeriodS;
using test::kRateHz;
using test::make_mock;

std::vector<SwitchEvent> drain(ControlLoop& loop) {
  std::vector<SwitchEvent> events;
  SwitchEvent e;
  while (loop.pop_event(e)) events.push_back(e);
  return events;
}

class RecordLog final : public TickObserver {
 public:
  explicit RecordLog(std::size_t capacity) { records.reserve(capacity); }
  void on_tick(const TickRecord& r) noexcept override {
    if (records.size() < records.capacity()) records.push_back(r);
  }
  std::vector<TickRecord> records;
};

// --- Stale state

TEST(StaleState, HoldsTheLastGoodPositionThenThePresentPoseUntilResumed) {
  auto hw = make_mock();
  hw.set_state(at(0.3, -0.6));
  ConstantTorque a("a", 1.0);
  RecordLog log(20);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_observer(&log);
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(5));

  hw.set_stale(true);
  hw.set_state(at(9.0, 9.0));  // never read while stale: the hold must not go there
  const Status held = loop.run_ticks(3);
  ASSERT_TRUE(held) << held.message;  // stale state does not end the run
  EXPECT_EQ(loop.ticks_done(), 8u);
  EXPECT_TRUE(loop.state_stale());
  EXPECT_EQ(loop.stale_ticks(), 3u);
  EXPECT_EQ(loop.active_controller(), &a);  // suspended, still in charge
  EXPECT_EQ(a.deactivations, 1);
  EXPECT_EQ(a.updates, 5);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(hw.last_command().position_rad[0], 0.3);
  EXPECT_EQ(hw.last_command().position_rad[1], -0.6);
  LoopStatus status;
  ASSERT_TRUE(loop.load_status(status));
  EXPECT_TRUE(status.state_stale);
  EXPECT_EQ(status.stale_ticks, 3u);

  // State returns with the arm elsewhere (a restarted robot, a reference that moved on): the
  // loop holds where the arm is now, and the controller stays suspended until told.
  hw.set_stale(false);
  hw.set_state(at(0.35, -0.55));
  ASSERT_TRUE(loop.run_ticks(2));
  EXPECT_FALSE(loop.state_stale());
  EXPECT_TRUE(loop.awaiting_resume());
  EXPECT_EQ(loop.stale_ticks(), 3u);
  EXPECT_EQ(a.activations, 1);
  EXPECT_EQ(a.updates, 5);
  EXPECT_EQ(loop.active_controller(), &a);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(hw.last_command().position_rad[0], 0.35);
  EXPECT_EQ(hw.last_command().position_rad[1], -0.55);

  // Told (the app re-approaches first): bumpless from the present state and the hold command.
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_FALSE(loop.awaiting_resume());
  EXPECT_EQ(a.activations, 2);
  EXPECT_EQ(a.activated_at.position_rad[0], 0.35);
  EXPECT_EQ(a.last_at_activation.mode, CommandMode::kPosition);
  EXPECT_EQ(a.last_at_activation.position_rad[1], -0.55);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kTorque);
  EXPECT_EQ(hw.last_command().torque_nm[0], 1.0);

  ASSERT_EQ(log.records.size(), 11u);
  for (std::size_t k = 0; k < log.records.size(); ++k)
    EXPECT_EQ(log.records[k].state_stale, k >= 5 && k < 8) << k;

  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, SwitchKind::kStaleState);
  EXPECT_EQ(events[0].tick, 5u);
  EXPECT_STREQ(events[0].from, "a");
  EXPECT_STREQ(events[0].to, kLoopHoldName);
  EXPECT_STREQ(events[0].detail, hal::MockHardware::kStaleMessage);
  EXPECT_EQ(events[1].kind, SwitchKind::kStateRestored);
  EXPECT_EQ(events[1].tick, 8u);
  EXPECT_STREQ(events[1].from, kLoopHoldName);
  EXPECT_STREQ(events[1].to, kLoopHoldName);
}

TEST(StaleState, ASwitchToTheHeldControllerResumesIt) {
  auto hw = make_mock();
  ConstantTorque a("a", 1.0);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(2));
  hw.set_stale(true);
  ASSERT_TRUE(loop.run_ticks(1));
  hw.set_stale(false);
  ASSERT_TRUE(loop.run_ticks(1));
  ASSERT_TRUE(loop.awaiting_resume());
  ASSERT_TRUE(loop.request_switch(&a));
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_FALSE(loop.awaiting_resume());
  EXPECT_EQ(a.activations, 2);
  EXPECT_EQ(hw.last_command().torque_nm[0], 1.0);
}

// The guard's position bound: whatever the controller asks, and across a stale episode whose
// return finds the arm elsewhere, no position command moves a joint faster than its rate.
TEST(StaleState, NoPositionCommandOutrunsTheVelocityBound) {
  class Jump final : public Controller {  // asks for 1 rad away at once
   public:
    const char* name() const noexcept override { return "jump"; }
    CommandMode claimed_interface() const noexcept override { return CommandMode::kPosition; }
    void configure(const ControllerConfig&) override {}
    Status activate(const JointState&, const JointCommand&) noexcept override { return Status::ok(); }
    Status update(const UpdateInput& in, JointCommand& cmd) noexcept override {
      cmd.mode = CommandMode::kPosition;
      cmd.dof = in.state->dof;
      cmd.position_rad = in.state->position_rad;
      cmd.position_rad[0] += 1.0;
      return Status::ok();
    }
    void deactivate() noexcept override {}
    void cleanup() override {}
  } jump;
  auto hw = make_mock();
  hw.set_state(at(0.0, 0.0));
  constexpr double kRateRadS = 1.5;  // Baxter's URDF <limit velocity> for s0..e1
  CommandGuardConfig guard;
  guard.max_position_rate_rad_s = {kRateRadS, kRateRadS};
  RecordLog log(40);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_command_guard(guard);
  loop.set_observer(&log);
  ASSERT_TRUE(loop.set_controller(&jump));
  ASSERT_TRUE(loop.run_ticks(10));
  hw.set_stale(true);
  ASSERT_TRUE(loop.run_ticks(5));
  hw.set_stale(false);
  hw.set_state(at(-0.8, 0.4));  // back, far from the hold
  ASSERT_TRUE(loop.run_ticks(5));
  ASSERT_TRUE(loop.set_controller(&jump));
  ASSERT_TRUE(loop.run_ticks(10));

  const double step_rad = kRateRadS * kPeriodS;
  ASSERT_EQ(log.records.size(), 30u);
  EXPECT_NEAR(log.records[0].command.position_rad[0], step_rad, 1e-12);  // from the measured pose
  for (std::size_t k = 1; k < log.records.size(); ++k) {
    const JointCommand& c = log.records[k].command;
    ASSERT_EQ(c.mode, CommandMode::kPosition) << k;
    // The hold at the returned pose is where the arm is: no step at all.
    const JointVector& from = k == 15 ? log.records[k].state.position_rad : log.records[k - 1].command.position_rad;
    for (std::size_t j = 0; j < 2; ++j) EXPECT_LE(std::abs(c.position_rad[j] - from[j]), step_rad + 1e-12) << k << "," << j;
  }
  EXPECT_EQ(log.records[15].command.position_rad[0], -0.8);
}

// --- Hold fallback

TEST(HoldFallback, AFaultWithoutAFallbackHoldsTheMeasuredPoseInPositionModeAndTheRunGoesOn) {
  auto hw = make_mock();
  hw.set_state(at(0.2, -0.4));
  test::Faulty nan(test::Faulty::Failure::kNan, 3);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.set_hold_fallback(true));
  ASSERT_TRUE(loop.set_controller(&nan));
  const Status status = loop.run_ticks(6);
  ASSERT_TRUE(status) << status.message;  // without the hold fallback the run stops here
  EXPECT_EQ(loop.ticks_done(), 6u);
  EXPECT_EQ(loop.active_controller(), nullptr);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(hw.last_command().position_rad[0], 0.2);
  EXPECT_EQ(hw.last_command().position_rad[1], -0.4);
  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SwitchKind::kNonFinite);
  EXPECT_EQ(events[0].tick, 3u);
  EXPECT_STREQ(events[0].to, kLoopHoldName);
}

TEST(HoldFallback, IsRefusedOnTorqueOnlyHardware) {
  auto hw = make_mock({CommandMode::kTorque});
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  EXPECT_FALSE(loop.set_hold_fallback(true));
  EXPECT_FALSE(loop.hold_fallback());
}

// A torque hold that says what it was asked: the held pose, and whether a measurement came.
class EchoHold final : public TorqueHold {
 public:
  void hold_torque_nm(const JointVector& hold_rad, const JointState* state, JointVector& torque_nm) noexcept override {
    torque_nm = hold_rad;  // 1 N m per rad of the held pose: the pose is readable off the torque
    measured = state != nullptr;
    ++calls;
  }
  int calls = 0;
  bool measured = false;
};

TEST(HoldFallback, OnTorqueOnlyHardwareATorqueHoldTakesTheFaultAtTheMeasuredPose) {
  auto hw = make_mock({CommandMode::kTorque});
  hw.set_state(at(0.2, -0.4));
  EchoHold hold;
  test::Faulty nan(test::Faulty::Failure::kNan, 3);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_torque_hold(&hold);
  EXPECT_TRUE(loop.can_hold());
  ASSERT_TRUE(loop.set_hold_fallback(true));
  ASSERT_TRUE(loop.set_controller(&nan));
  const Status status = loop.run_ticks(6);
  ASSERT_TRUE(status) << status.message;
  EXPECT_EQ(loop.active_controller(), nullptr);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kTorque);
  EXPECT_EQ(hw.last_command().torque_nm[0], 0.2);
  EXPECT_EQ(hw.last_command().torque_nm[1], -0.4);
  EXPECT_TRUE(hold.measured);  // closed loop: this tick's state given
  EXPECT_EQ(hold.calls, 3);     // ticks 3, 4 and 5
}

TEST(StaleState, OnTorqueOnlyHardwareTheTorqueHoldIsAskedOpenLoopAtTheLastGoodPose) {
  auto hw = make_mock({CommandMode::kTorque});
  hw.set_state(at(0.3, 0.1));
  EchoHold hold;
  ConstantTorque a("a", 0.0);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_torque_hold(&hold);
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(2));
  hw.set_state(at(0.9, 0.9));  // what a stale HAL leaves is no measurement: not held to
  hw.set_stale(true);
  ASSERT_TRUE(loop.run_ticks(3));
  EXPECT_EQ(hw.last_command().mode, CommandMode::kTorque);
  EXPECT_EQ(hw.last_command().torque_nm[0], 0.3);
  EXPECT_EQ(hw.last_command().torque_nm[1], 0.1);
  EXPECT_FALSE(hold.measured);  // open loop: no state
}

TEST(HoldFallback, APositionArmIgnoresTheTorqueHold) {
  auto hw = make_mock();
  hw.set_state(at(0.2, -0.4));
  EchoHold hold;
  test::Faulty nan(test::Faulty::Failure::kNan, 1);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_torque_hold(&hold);
  ASSERT_TRUE(loop.set_hold_fallback(true));
  ASSERT_TRUE(loop.set_controller(&nan));
  ASSERT_TRUE(loop.run_ticks(3));
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(hold.calls, 0);
}

// Torque-only: the hold is zero torque, reached and left through the rate limit, so
// neither end of the stale episode makes the torque jump.
TEST(StaleState, OnTorqueOnlyHardwareTheHoldIsZeroTorqueWithinTheRateBound) {
  auto hw = make_mock({CommandMode::kTorque});
  constexpr double kTorqueRateNmS = 1000.0;  // libfranka's kMaxTorqueRate: 2 N m per 2 ms tick
  ConstantTorque a("a", 7.0);
  RecordLog log(20);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_command_guard({kTorqueRateNmS, true});
  loop.set_observer(&log);
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(5));
  hw.set_stale(true);
  ASSERT_TRUE(loop.run_ticks(5));
  hw.set_stale(false);
  ASSERT_TRUE(loop.run_ticks(5));

  // From rest (measured 0 N m) up to 7, down to the 0 N m hold, up to 7 again, 2 N m a tick.
  const double expected[] = {2, 4, 6, 7, 7, 5, 3, 1, 0, 0, 2, 4, 6, 7, 7};
  ASSERT_EQ(log.records.size(), 15u);
  for (std::size_t k = 0; k < 15; ++k) {
    EXPECT_EQ(log.records[k].command.mode, CommandMode::kTorque) << k;
    EXPECT_DOUBLE_EQ(log.records[k].command.torque_nm[0], expected[k]) << k;
  }
}

TEST(StaleState, BeforeAnyStateTheLoopSendsNothingAndActivatesOnTheFirst) {
  auto hw = make_mock();
  hw.set_state(at(0.1, 0.2));
  hw.set_stale(true);
  ConstantTorque a("a", 1.0);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(3));
  EXPECT_EQ(hw.last_command().mode, CommandMode::kNone);  // no position known to hold
  EXPECT_EQ(a.activations, 0);
  EXPECT_EQ(a.deactivations, 0);  // never active, so never deactivated

  hw.set_stale(false);
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_EQ(a.activations, 1);
  EXPECT_EQ(a.activated_at.position_rad[1], 0.2);
  EXPECT_EQ(a.last_at_activation.mode, CommandMode::kNone);
  EXPECT_EQ(hw.last_command().torque_nm[0], 1.0);
  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, SwitchKind::kStaleState);
  EXPECT_EQ(events[0].tick, 0u);
  EXPECT_EQ(events[1].kind, SwitchKind::kStateRestored);
  EXPECT_EQ(events[1].tick, 3u);
}

TEST(StaleState, ASwitchRequestedWhileStaleWaitsForFreshState) {
  auto hw = make_mock();
  ConstantTorque a("a", 1.0), b("b", -1.0);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(2));
  hw.set_stale(true);
  ASSERT_TRUE(loop.run_ticks(1));
  ASSERT_TRUE(loop.request_switch(&b));
  ASSERT_TRUE(loop.run_ticks(2));
  EXPECT_TRUE(loop.switch_pending());
  EXPECT_EQ(b.activations, 0);

  hw.set_stale(false);
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_FALSE(loop.switch_pending());
  EXPECT_EQ(loop.active_controller(), &b);
  EXPECT_EQ(a.activations, 1);    // not woken only to be put away again
  EXPECT_EQ(a.deactivations, 1);  // at the stale read, not again at the switch
  EXPECT_EQ(b.activations, 1);
  EXPECT_EQ(hw.last_command().torque_nm[0], -1.0);
  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].kind, SwitchKind::kStaleState);
  EXPECT_EQ(events[1].kind, SwitchKind::kStateRestored);
  EXPECT_EQ(events[2].kind, SwitchKind::kSwitched);
  EXPECT_EQ(events[2].tick, 5u);
  EXPECT_STREQ(events[2].to, "b");
}

TEST(StaleState, AnErrorReadStillStopsTheRun) {
  struct Broken final : HardwareInterface {
    const char* name() const noexcept override { return "broken"; }
    std::size_t dof() const noexcept override { return 1; }
    std::vector<std::string> joint_names() const override { return {"j"}; }
    JointVector effort_limit_nm() const noexcept override { return {}; }
    bool supports(CommandMode mode) const noexcept override { return mode == CommandMode::kTorque; }
    bool steps_time() const noexcept override { return true; }
    Status read(JointState&) noexcept override { return Status::error("broken: bus off"); }
    Status write(const JointCommand&) noexcept override { return Status::ok(); }
  } hw;
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  const Status status = loop.run_ticks(3);
  EXPECT_FALSE(status);
  EXPECT_FALSE(status.is_stale());
  EXPECT_STREQ(status.message, "broken: bus off");
  EXPECT_EQ(loop.ticks_done(), 0u);
}

// --- Overrun fault

// Spins past its tick's deadline on every update: 1.5 periods of compute from a tick that
// starts no earlier than one period before its deadline ends half a period late, always.
class Slow final : public Controller {
 public:
  explicit Slow(double period_s) : spin_(std::chrono::duration<double>(1.5 * period_s)) {}
  const char* name() const noexcept override { return "slow"; }
  CommandMode claimed_interface() const noexcept override { return CommandMode::kTorque; }
  void configure(const ControllerConfig&) override {}
  Status activate(const JointState&, const JointCommand&) noexcept override { return Status::ok(); }
  Status update(const UpdateInput& in, JointCommand& cmd) noexcept override {
    const auto until = std::chrono::steady_clock::now() + spin_;
    while (std::chrono::steady_clock::now() < until) {
    }
    ++updates;
    cmd.mode = CommandMode::kTorque;
    cmd.dof = in.state->dof;
    cmd.torque_nm.fill(0.0);
    cmd.torque_nm[0] = 0.5;
    return Status::ok();
  }
  void deactivate() noexcept override { ++deactivations; }
  void cleanup() override {}

  int updates = 0;
  int deactivations = 0;

 private:
  std::chrono::duration<double> spin_;
};

constexpr double kSlowRateHz = 200.0;

TEST(OverrunFault, ASlowControllerGivesWayToTheFallbackAfterTheConfiguredLateTicks) {
  auto hw = make_mock();
  Slow slow(1.0 / kSlowRateHz);
  ConstantTorque fallback("fallback", 0.0);
  LoopConfig config{kSlowRateHz, ClockMode::kWallClock};
  config.overrun_fault_ticks = 3;
  ControlLoop loop(hw, config);
  ASSERT_TRUE(loop.set_fallback(&fallback));
  ASSERT_TRUE(loop.set_controller(&slow));
  ASSERT_TRUE(loop.run_ticks(5));  // the run goes on
  EXPECT_EQ(slow.updates, 3);
  EXPECT_EQ(slow.deactivations, 1);
  EXPECT_EQ(fallback.activations, 1);
  EXPECT_EQ(fallback.updates, 2);
  EXPECT_EQ(hw.last_command().torque_nm[0], 0.0);
  const auto events = drain(loop);
  ASSERT_GE(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SwitchKind::kOverrun);
  EXPECT_EQ(events[0].tick, 3u);  // recorded after the third late tick, before the fourth
  EXPECT_STREQ(events[0].from, "slow");
  EXPECT_STREQ(events[0].to, "fallback");
}

TEST(OverrunFault, WithoutAFallbackTheLoopHoldsAndTheRunGoesOn) {
  auto hw = make_mock();
  hw.set_state(at(0.25, -0.75));
  Slow slow(1.0 / kSlowRateHz);
  LoopConfig config{kSlowRateHz, ClockMode::kWallClock};
  config.overrun_fault_ticks = 2;
  ControlLoop loop(hw, config);
  ASSERT_TRUE(loop.set_controller(&slow));
  ASSERT_TRUE(loop.run_ticks(4));
  EXPECT_EQ(loop.ticks_done(), 4u);
  EXPECT_EQ(slow.updates, 2);
  EXPECT_EQ(loop.active_controller(), nullptr);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(hw.last_command().position_rad[0], 0.25);
  EXPECT_EQ(hw.last_command().position_rad[1], -0.75);
  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SwitchKind::kOverrun);
  EXPECT_STREQ(events[0].to, kLoopHoldName);
}

TEST(OverrunFault, ZeroTurnsItOff) {
  auto hw = make_mock();
  Slow slow(1.0 / kSlowRateHz);
  LoopConfig config{kSlowRateHz, ClockMode::kWallClock};
  config.overrun_fault_ticks = 0;
  ControlLoop loop(hw, config);
  ASSERT_TRUE(loop.set_controller(&slow));
  ASSERT_TRUE(loop.run_ticks(4));
  EXPECT_EQ(slow.updates, 4);
  EXPECT_GE(loop.overruns(), 4u);
  EXPECT_EQ(loop.active_controller(), &slow);
  EXPECT_TRUE(drain(loop).empty());
}

}  // namespace
}  // namespace purkinje
