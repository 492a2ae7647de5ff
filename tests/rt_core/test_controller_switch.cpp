// Switching while the loop runs: hand-over at a tick boundary, bumpless start, the
// torque-step bound, modes, and fallback on a faulty controller.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/plugin_loader.hpp"
#include "switch_test_controllers.hpp"

namespace purkinje {
namespace {

using test::ConstantTorque;
using test::CountingTorque;
using test::Faulty;

constexpr double kRateHz = 500.0;
constexpr double kPeriodS = 1.0 / kRateHz;
constexpr double kEffortLimitNm = 10.0;
// libfranka's kMaxTorqueRate (1000 N m/s): 2 N m per 2 ms tick.
constexpr double kTorqueRateNmS = 1000.0;
constexpr double kStepNm = kTorqueRateNmS * kPeriodS;

hal::MockHardware make_mock(std::vector<CommandMode> modes = {CommandMode::kPosition, CommandMode::kTorque}) {
  return hal::MockHardware(2, {"a", "b"}, JointVector{kEffortLimitNm, kEffortLimitNm}, true, std::move(modes), kPeriodS);
}

ControllerConfig two_joint_config() {
  ControllerConfig config;
  config.dof = 2;
  config.period_s = kPeriodS;
  config.joint_names = {"a", "b"};
  config.effort_limit_nm = {kEffortLimitNm, kEffortLimitNm};
  return config;
}

// Every command the loop wrote, and whether it was finite.
class CommandLog final : public TickObserver {
 public:
  explicit CommandLog(std::size_t capacity) { commands.reserve(capacity); }
  void on_tick(const TickRecord& r) noexcept override {
    if (commands.size() < commands.capacity()) commands.push_back(r.command);
  }
  bool all_finite() const {
    for (const JointCommand& c : commands)
      for (std::size_t j = 0; j < c.dof; ++j)
        if (!std::isfinite(c.torque_nm[j]) || !std::isfinite(c.position_rad[j])) return false;
    return true;
  }
  // Largest |tau_k - tau_{k-1}| over consecutive torque-mode ticks.
  double max_torque_step_nm() const {
    double step = 0.0;
    for (std::size_t k = 1; k < commands.size(); ++k)
      if (commands[k].mode == CommandMode::kTorque && commands[k - 1].mode == CommandMode::kTorque)
        for (std::size_t j = 0; j < commands[k].dof; ++j)
          step = std::max(step, std::abs(commands[k].torque_nm[j] - commands[k - 1].torque_nm[j]));
    return step;
  }
  std::vector<JointCommand> commands;
};

std::vector<SwitchEvent> drain(ControlLoop& loop) {
  std::vector<SwitchEvent> events;
  SwitchEvent e;
  while (loop.pop_event(e)) events.push_back(e);
  return events;
}

TEST(ControllerSwitch, TakesEffectAtTheNextTickFromThePresentStateAndLastCommand) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ConstantTorque a("a", 1.0), b("b", -1.0);
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(3));
  ASSERT_TRUE(loop.request_switch(&b));
  EXPECT_TRUE(loop.switch_pending());
  EXPECT_EQ(loop.active_controller(), &a);  // nothing happens between ticks
  EXPECT_EQ(b.activations, 0);

  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_FALSE(loop.switch_pending());
  EXPECT_EQ(loop.active_controller(), &b);
  EXPECT_EQ(a.deactivations, 1);
  EXPECT_EQ(a.updates, 3);  // a did not run in the switch tick
  EXPECT_EQ(b.activations, 1);
  EXPECT_EQ(b.updates, 1);
  EXPECT_EQ(b.last_at_activation.mode, CommandMode::kTorque);
  EXPECT_EQ(b.last_at_activation.torque_nm[0], 1.0);  // a's command
  EXPECT_EQ(b.activated_at.effort_nm[0], 1.0);        // the mock echoes a's torque as effort
  EXPECT_EQ(hw.last_command().torque_nm[0], -1.0);

  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].tick, 3u);
  EXPECT_EQ(events[0].kind, SwitchKind::kSwitched);
  EXPECT_STREQ(events[0].from, "a");
  EXPECT_STREQ(events[0].to, "b");
}

TEST(ControllerSwitch, ASecondRequestWaitsForTheFirst) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ConstantTorque a("a", 0.0), b("b", 0.0);
  ASSERT_TRUE(loop.request_switch(&a));
  EXPECT_FALSE(loop.request_switch(&b));
  EXPECT_FALSE(loop.request_switch(nullptr));
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_EQ(loop.active_controller(), &a);
  EXPECT_TRUE(loop.request_switch(&b));
}

TEST(ControllerSwitch, RefusesAControllerWhoseInterfaceTheHardwareLacks) {
  auto hw = make_mock({CommandMode::kPosition});
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ConstantTorque a("a", 0.0);
  EXPECT_FALSE(loop.request_switch(&a));
  EXPECT_FALSE(loop.set_fallback(&a));
  EXPECT_FALSE(loop.switch_pending());
}

TEST(ControllerSwitch, ARefusedActivationLeavesTheOldControllerInCharge) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ConstantTorque a("a", 0.5);
  Faulty refusing(Faulty::Failure::kRefuseActivate, 0);
  ASSERT_TRUE(loop.set_controller(&a));
  ASSERT_TRUE(loop.run_ticks(2));
  ASSERT_TRUE(loop.request_switch(&refusing));
  ASSERT_TRUE(loop.run_ticks(2));
  EXPECT_EQ(loop.active_controller(), &a);
  EXPECT_EQ(a.deactivations, 0);
  EXPECT_EQ(a.updates, 4);
  EXPECT_EQ(refusing.updates, 0);
  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SwitchKind::kActivateFailed);
  EXPECT_STREQ(events[0].from, "a");
  EXPECT_STREQ(events[0].to, "faulty");
  EXPECT_STREQ(events[0].detail, "faulty: refuses to activate");
}

TEST(ControllerSwitch, AControllerKeepsItsStateAcrossASwapAwayAndBack) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  constexpr double kStepNm = 0.001;
  CountingTorque counting(kStepNm);
  ConstantTorque other("other", 0.0);
  ASSERT_TRUE(loop.set_controller(&counting));
  ASSERT_TRUE(loop.run_ticks(40));
  ASSERT_TRUE(loop.request_switch(&other));
  ASSERT_TRUE(loop.run_ticks(25));
  ASSERT_TRUE(loop.request_switch(&counting));
  ASSERT_TRUE(loop.run_ticks(1));
  // 40 updates before the swap away, none while away, the 41st on return.
  EXPECT_EQ(counting.count, 41);
  EXPECT_DOUBLE_EQ(hw.last_command().torque_nm[0], 41 * kStepNm);
}

// Two controllers 16 N m apart, swapped every 20 ticks: without the limiter the torque
// jumps 16 N m at each swap; with it no tick moves more than 2 N m.
double largest_step_over_swaps(double rate_nm_s, CommandLog& log) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_command_guard({rate_nm_s, true});
  loop.set_observer(&log);
  ConstantTorque up("up", 8.0), down("down", -8.0);
  EXPECT_TRUE(loop.set_controller(&up));
  for (int swap = 0; swap < 10; ++swap) {
    EXPECT_TRUE(loop.run_ticks(20));
    EXPECT_TRUE(loop.request_switch(swap % 2 == 0 ? static_cast<Controller*>(&down) : &up));
  }
  EXPECT_TRUE(loop.run_ticks(20));
  return log.max_torque_step_nm();
}

TEST(ControllerSwitch, TheTorqueStepAtASwitchIsBoundedByTheRateLimit) {
  CommandLog unlimited(300), limited(300);
  EXPECT_DOUBLE_EQ(largest_step_over_swaps(0.0, unlimited), 16.0);
  const double step = largest_step_over_swaps(kTorqueRateNmS, limited);
  EXPECT_LE(step, kStepNm + 1e-12);
  EXPECT_NEAR(step, kStepNm, 1e-12);  // the limiter was what held it
  // 16 N m at 2 N m per tick takes 8 ticks: 20 ticks per swap leave each level reached.
  EXPECT_DOUBLE_EQ(limited.commands[19].torque_nm[0], 8.0);
  EXPECT_DOUBLE_EQ(limited.commands[39].torque_nm[0], -8.0);
  EXPECT_DOUBLE_EQ(limited.commands[20].torque_nm[0], 8.0 - kStepNm);
}

TEST(ControllerSwitch, SwitchesBetweenTorqueAndPositionModeAtOneTick) {
  auto hw = make_mock();
  LoadedController hold = LoadedController::load("hold", {PURKINJE_TEST_PLUGIN_DIR});
  LoadedController position = LoadedController::load("position", {PURKINJE_TEST_PLUGIN_DIR});
  hold.configure(two_joint_config());
  position.configure(two_joint_config());

  // 0.02 rad per tick on joint a: 10 rad/s, so hold's first command after the ramp is pure
  // damping -kd qdot = -1.5 * 10 = -15 N m, clipped by hold to the 10 N m limit; the
  // limiter takes it in 2 N m steps.
  struct Ramp final : ReferenceSource {
    void sample(std::uint64_t tick, JointReference& out) noexcept override {
      out = JointReference{};
      out.dof = 2;
      out.position_rad[0] = 0.02 * static_cast<double>(tick);
    }
  } ramp;
  CommandLog log(100);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_command_guard({kTorqueRateNmS, true});
  loop.set_reference(&ramp);
  loop.set_observer(&log);
  ASSERT_TRUE(loop.set_controller(&hold.controller()));
  ASSERT_TRUE(loop.run_ticks(5));
  ASSERT_TRUE(loop.request_switch(&position.controller()));
  ASSERT_TRUE(loop.run_ticks(5));
  ASSERT_TRUE(loop.request_switch(&hold.controller()));
  ASSERT_TRUE(loop.run_ticks(10));

  for (int k = 0; k < 5; ++k) EXPECT_EQ(log.commands[k].mode, CommandMode::kTorque) << k;
  for (int k = 5; k < 10; ++k) EXPECT_EQ(log.commands[k].mode, CommandMode::kPosition) << k;
  for (int k = 10; k < 20; ++k) EXPECT_EQ(log.commands[k].mode, CommandMode::kTorque) << k;
  EXPECT_DOUBLE_EQ(log.commands[9].position_rad[0], 0.02 * 9);
  // Back in torque mode the step counts from the measured torque, 0 N m on the still mock.
  EXPECT_DOUBLE_EQ(log.commands[10].torque_nm[0], -kStepNm);
  EXPECT_LE(log.max_torque_step_nm(), kStepNm + 1e-12);
}

// --- Fallback

struct FallbackCase {
  Faulty::Failure failure;
  SwitchKind kind;
  const char* detail;
};

class FallbackTest : public ::testing::TestWithParam<FallbackCase> {};

TEST_P(FallbackTest, TheFallbackTakesOverInTheTickTheControllerFaults) {
  const FallbackCase c = GetParam();
  auto hw = make_mock();
  JointState moving;
  moving.velocity_rad_s = {0.4, -0.2};
  hw.set_state(moving);
  LoadedController hold = LoadedController::load("hold", {PURKINJE_TEST_PLUGIN_DIR});
  hold.configure(two_joint_config());
  constexpr int kGoodUpdates = 7;
  Faulty faulty(c.failure, kGoodUpdates, kEffortLimitNm);

  CommandLog log(50);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_observer(&log);
  ASSERT_TRUE(loop.set_fallback(&hold.controller()));
  ASSERT_TRUE(loop.set_controller(&faulty));
  const Status status = loop.run_ticks(20);
  ASSERT_TRUE(status) << status.message;  // the run goes on
  EXPECT_EQ(loop.ticks_done(), 20u);
  EXPECT_EQ(loop.active_controller(), &hold.controller());
  EXPECT_EQ(faulty.deactivations, 1);
  EXPECT_TRUE(log.all_finite());

  // The faulting tick (the 8th) already carries hold's first command: pure damping, -kd qdot
  // with hold's default kd of 1.5 N m s/rad (the mock keeps the velocity it was given).
  const JointCommand& fault_tick = log.commands[kGoodUpdates];
  EXPECT_EQ(fault_tick.mode, CommandMode::kTorque);
  EXPECT_DOUBLE_EQ(fault_tick.torque_nm[0], -1.5 * 0.4);
  EXPECT_DOUBLE_EQ(fault_tick.torque_nm[1], -1.5 * -0.2);
  EXPECT_EQ(log.commands[kGoodUpdates - 1].torque_nm[0], 0.0);  // faulty's last good command

  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].tick, static_cast<std::uint64_t>(kGoodUpdates));
  EXPECT_EQ(events[0].kind, c.kind);
  EXPECT_STREQ(events[0].from, "faulty");
  EXPECT_STREQ(events[0].to, "hold");
  EXPECT_STREQ(events[0].detail, c.detail);
}

INSTANTIATE_TEST_SUITE_P(
    Faults, FallbackTest,
    ::testing::Values(FallbackCase{Faulty::Failure::kNan, SwitchKind::kNonFinite, "non-finite torque command"},
                      FallbackCase{Faulty::Failure::kInf, SwitchKind::kNonFinite, "non-finite torque command"},
                      FallbackCase{Faulty::Failure::kError, SwitchKind::kUpdateError, "faulty: asked to fail"},
                      FallbackCase{Faulty::Failure::kOverEffort, SwitchKind::kOverEffort,
                                   "torque beyond the joint's effort limit"},
                      FallbackCase{Faulty::Failure::kNoMode, SwitchKind::kBadCommand, "command without a mode"}),
    [](const auto& info) { return std::string(to_string(info.param.kind)) + std::to_string(info.index); });

TEST(Fallback, TakesOverFromAControllerThatRefusesItsFirstActivation) {
  auto hw = make_mock();
  ConstantTorque fallback("fallback", 0.25);
  Faulty refusing(Faulty::Failure::kRefuseActivate, 0);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.set_fallback(&fallback));
  ASSERT_TRUE(loop.set_controller(&refusing));
  ASSERT_TRUE(loop.run_ticks(3));
  EXPECT_EQ(refusing.deactivations, 0);  // never active, so never deactivated
  EXPECT_EQ(fallback.activations, 1);
  EXPECT_EQ(fallback.updates, 3);
  EXPECT_EQ(hw.last_command().torque_nm[0], 0.25);
  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].tick, 0u);
  EXPECT_EQ(events[0].kind, SwitchKind::kActivateFailed);
  EXPECT_STREQ(events[0].to, "fallback");
}

TEST(Fallback, WithoutOneANanBecomesTheLoopsHoldAndTheRunStops) {
  auto hw = make_mock();
  JointState s;
  s.position_rad = {0.3, -0.6};
  hw.set_state(s);
  Faulty faulty(Faulty::Failure::kNan, 4);
  CommandLog log(20);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_observer(&log);
  ASSERT_TRUE(loop.set_controller(&faulty));
  const Status status = loop.run_ticks(20);
  EXPECT_FALSE(status);
  EXPECT_STREQ(status.message, "non-finite torque command");
  EXPECT_EQ(loop.ticks_done(), 5u);
  EXPECT_TRUE(log.all_finite());
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(hw.last_command().position_rad[0], 0.3);
  EXPECT_EQ(hw.last_command().position_rad[1], -0.6);
  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_STREQ(events[0].to, kLoopHoldName);
}

TEST(Fallback, AFaultyFallbackGivesWayToTheLoopsHold) {
  auto hw = make_mock({CommandMode::kTorque});
  Faulty faulty(Faulty::Failure::kError, 2);
  Faulty faulty_fallback(Faulty::Failure::kNan, 0);
  CommandLog log(20);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.set_observer(&log);
  ASSERT_TRUE(loop.set_fallback(&faulty_fallback));
  ASSERT_TRUE(loop.set_controller(&faulty));
  EXPECT_FALSE(loop.run_ticks(20));
  EXPECT_EQ(loop.ticks_done(), 3u);
  EXPECT_TRUE(log.all_finite());
  // No position mode on this hardware: the loop's hold is zero torque.
  EXPECT_EQ(hw.last_command().mode, CommandMode::kTorque);
  EXPECT_EQ(hw.last_command().torque_nm[1], 0.0);
  const auto events = drain(loop);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, SwitchKind::kUpdateError);
  EXPECT_EQ(events[1].kind, SwitchKind::kNonFinite);
  EXPECT_STREQ(events[1].to, kLoopHoldName);
  EXPECT_EQ(events[1].tick, 2u);  // the same tick
}

TEST(LoopStatus, IsPublishedAtTheEndOfEveryRun) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  LoopStatus status;
  EXPECT_FALSE(loop.load_status(status));
  ASSERT_TRUE(loop.run_ticks(7));
  ASSERT_TRUE(loop.load_status(status));
  EXPECT_EQ(status.ticks, 7u);
  EXPECT_DOUBLE_EQ(status.time_s, 7 * kPeriodS);
  EXPECT_GT(status.tick_max_us, 0.0);
  EXPECT_LE(status.tick_p50_us, status.tick_max_us);
}

}  // namespace
}  // namespace purkinje
