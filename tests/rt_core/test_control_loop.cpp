#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <memory>
#include <stdexcept>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje {
namespace {

constexpr double kRateHz = 500.0;
constexpr double kPeriodS = 1.0 / kRateHz;

hal::MockHardware make_mock(bool steps_time = true,
                            std::vector<CommandMode> modes = {CommandMode::kPosition, CommandMode::kTorque}) {
  return hal::MockHardware(2, {"a", "b"}, JointVector{10.0, 10.0}, steps_time, std::move(modes), kPeriodS);
}

// Sends torque = loop time on joint 0, and remembers what the loop gave it.
class RecordingController final : public Controller {
 public:
  const char* name() const noexcept override { return "recording"; }
  CommandMode claimed_interface() const noexcept override { return mode; }
  void configure(const ControllerConfig&) override {}
  Status activate(const JointState& state, const JointCommand& last) noexcept override {
    ++activations;
    activated_at = state;
    last_at_activation = last;
    return Status::ok();
  }
  Status update(const UpdateInput& in, JointCommand& cmd) noexcept override {
    if (updates == fail_at_update) return Status::error("recording: asked to fail");
    if (activations == 0) return Status::error("recording: update before activate");
    ++updates;
    last_time_s = in.time_s;
    last_period_s = in.period_s;
    last_reference = *in.reference;
    cmd.mode = CommandMode::kTorque;
    cmd.dof = in.state->dof;
    cmd.torque_nm = {};
    cmd.torque_nm[0] = in.time_s;
    return Status::ok();
  }
  void deactivate() noexcept override { ++deactivations; }
  void cleanup() override {}

  CommandMode mode = CommandMode::kTorque;
  int activations = 0;
  int deactivations = 0;
  int updates = 0;
  int fail_at_update = -1;
  double last_time_s = -1.0;
  double last_period_s = -1.0;
  JointState activated_at;
  JointCommand last_at_activation;
  JointReference last_reference;
};

class RampReference final : public ReferenceSource {
 public:
  void sample(std::uint64_t tick, JointReference& out) noexcept override {
    out = JointReference{};
    out.dof = 2;
    out.position_rad[0] = 0.001 * static_cast<double>(tick);
  }
};

class CountingObserver final : public TickObserver {
 public:
  void on_tick(const TickRecord& r) noexcept override {
    if (r.tick != seen) out_of_order = true;
    ++seen;
  }
  std::uint64_t seen = 0;
  bool out_of_order = false;
};

TEST(ControlLoop, LockstepCountsTicksAndTime) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.run_ticks(100));
  EXPECT_EQ(loop.ticks_done(), 100u);
  EXPECT_EQ(hw.reads(), 100u);
  EXPECT_EQ(hw.writes(), 100u);
  EXPECT_DOUBLE_EQ(loop.time_s(), 100 * kPeriodS);
  EXPECT_EQ(loop.stats().count(), 100u);
  EXPECT_EQ(loop.overruns(), 0u);
}

TEST(ControlLoop, WithoutControllerHoldsFirstPositionInPositionMode) {
  auto hw = make_mock();
  JointState s;
  s.position_rad = {0.3, -0.7};
  hw.set_state(s);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.run_ticks(10));
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(hw.last_command().position_rad[0], 0.3);
  EXPECT_EQ(hw.last_command().position_rad[1], -0.7);
  EXPECT_EQ(hw.state().velocity_rad_s[0], 0.0);  // held still
}

TEST(ControlLoop, WithoutControllerOrPositionModeSendsZeroTorque) {
  auto hw = make_mock(true, {CommandMode::kTorque});
  JointState s;
  s.effort_nm = {4.0, 4.0};
  hw.set_state(s);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_EQ(hw.last_command().mode, CommandMode::kTorque);
  EXPECT_EQ(hw.state().effort_nm[0], 0.0);
  EXPECT_EQ(hw.state().effort_nm[1], 0.0);
}

TEST(ControlLoop, ControllerCommandsReachTheHardware) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  RecordingController c;
  ASSERT_TRUE(loop.set_controller(&c));
  ASSERT_TRUE(loop.run_ticks(25));
  EXPECT_EQ(c.activations, 1);
  EXPECT_EQ(c.updates, 25);
  EXPECT_DOUBLE_EQ(c.last_time_s, 24 * kPeriodS);  // the 25th tick starts at 24 periods
  EXPECT_DOUBLE_EQ(c.last_period_s, kPeriodS);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kTorque);
  EXPECT_DOUBLE_EQ(hw.state().effort_nm[0], 24 * kPeriodS);
  EXPECT_EQ(loop.last_command().torque_nm[0], hw.last_command().torque_nm[0]);
}

TEST(ControlLoop, ActivationSeesPresentStateAndLastCommand) {
  auto hw = make_mock();
  JointState s;
  s.position_rad = {0.25, 0.5};
  hw.set_state(s);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  ASSERT_TRUE(loop.run_ticks(3));  // holding in position mode
  RecordingController c;
  ASSERT_TRUE(loop.set_controller(&c));
  ASSERT_TRUE(loop.run_ticks(2));
  EXPECT_EQ(c.activations, 1);
  EXPECT_EQ(c.activated_at.position_rad[0], 0.25);
  EXPECT_EQ(c.last_at_activation.mode, CommandMode::kPosition);
  EXPECT_EQ(c.last_at_activation.position_rad[1], 0.5);
  // Swapping out deactivates the active controller.
  ASSERT_TRUE(loop.set_controller(nullptr));
  EXPECT_EQ(c.deactivations, 1);
}

TEST(ControlLoop, NullReferenceHoldsThePositionReadFirst) {
  auto hw = make_mock();
  JointState s;
  s.position_rad = {0.1, 0.2};
  hw.set_state(s);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  RecordingController c;
  ASSERT_TRUE(loop.set_controller(&c));
  ASSERT_TRUE(loop.run_ticks(5));
  EXPECT_EQ(c.last_reference.dof, 2u);
  EXPECT_EQ(c.last_reference.position_rad[0], 0.1);
  EXPECT_EQ(c.last_reference.position_rad[1], 0.2);
  EXPECT_EQ(c.last_reference.velocity_rad_s[0], 0.0);
}

TEST(ControlLoop, ReferenceIsSampledByTick) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  RampReference ramp;
  RecordingController c;
  loop.set_reference(&ramp);
  ASSERT_TRUE(loop.set_controller(&c));
  ASSERT_TRUE(loop.run_ticks(8));
  EXPECT_DOUBLE_EQ(c.last_reference.position_rad[0], 0.001 * 7);
}

TEST(ControlLoop, UpdateErrorWithoutFallbackHoldsThenStopsTheRun) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  RecordingController c;
  c.fail_at_update = 5;
  ASSERT_TRUE(loop.set_controller(&c));
  const Status status = loop.run_ticks(100);
  EXPECT_FALSE(status);
  EXPECT_STREQ(status.message, "recording: asked to fail");
  // The failing tick is the sixth: it wrote the loop's position hold, not the controller's command.
  EXPECT_EQ(loop.ticks_done(), 6u);
  EXPECT_EQ(hw.writes(), 6u);
  EXPECT_EQ(hw.last_command().mode, CommandMode::kPosition);
  EXPECT_EQ(c.deactivations, 1);
  EXPECT_EQ(loop.active_controller(), nullptr);
}

TEST(ControlLoop, RefusesControllerClaimingAnAbsentInterface) {
  auto hw = make_mock(true, {CommandMode::kTorque});
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  RecordingController c;
  c.mode = CommandMode::kPosition;
  EXPECT_FALSE(loop.set_controller(&c));
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_EQ(c.activations, 0);
}

TEST(ControlLoop, LockstepNeedsABackendThatStepsTime) {
  auto hw = make_mock(false);
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  RecordingController c;
  EXPECT_FALSE(loop.set_controller(&c));
  EXPECT_FALSE(loop.run_ticks(1));
  EXPECT_EQ(hw.writes(), 0u);
}

TEST(ControlLoop, RejectsNonPositiveRate) {
  auto hw = make_mock();
  EXPECT_THROW(ControlLoop(hw, {0.0, ClockMode::kLockstep}), purkinje::ConfigError);
  EXPECT_THROW(ControlLoop(hw, {-5.0, ClockMode::kLockstep}), purkinje::ConfigError);
}

TEST(ControlLoop, ObserverAndTelemetrySeeEveryTickAndDropsAreCounted) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  auto ring = std::make_unique<TelemetryRing>();
  CountingObserver observer;
  loop.set_observer(&observer);
  loop.set_telemetry(ring.get());
  constexpr std::uint64_t kExtra = 10;
  ASSERT_TRUE(loop.run_ticks(TelemetryRing::capacity() + kExtra));
  EXPECT_EQ(observer.seen, TelemetryRing::capacity() + kExtra);
  EXPECT_FALSE(observer.out_of_order);
  EXPECT_EQ(ring->size(), TelemetryRing::capacity());
  EXPECT_EQ(loop.telemetry_dropped(), kExtra);
  TickRecord first;
  ASSERT_TRUE(ring->try_pop(first));
  EXPECT_EQ(first.tick, 0u);
  EXPECT_EQ(first.command.mode, CommandMode::kPosition);
}

TEST(ControlLoop, StopRequestEndsOneRunOnly) {
  auto hw = make_mock();
  ControlLoop loop(hw, {kRateHz, ClockMode::kLockstep});
  loop.request_stop();
  ASSERT_TRUE(loop.run_ticks(10));
  EXPECT_EQ(loop.ticks_done(), 0u);
  ASSERT_TRUE(loop.run_ticks(10));
  EXPECT_EQ(loop.ticks_done(), 10u);
}

TEST(ControlLoop, WallClockPacesToThePeriod) {
  auto hw = make_mock(false);
  ControlLoop loop(hw, {kRateHz, ClockMode::kWallClock});
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(loop.run_ticks(50));
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(loop.ticks_done(), 50u);
  // The first tick starts at once, the 50th no earlier than 49 periods later.
  EXPECT_GE(elapsed_s, 49 * kPeriodS);
  EXPECT_GE(loop.time_s(), 50 * kPeriodS - 1e-12);
}

// Busy for `busy_s` of monotonic time in its first update.
class SlowFirstTick final : public Controller {
 public:
  explicit SlowFirstTick(double busy_s) : busy_s_(busy_s) {}
  const char* name() const noexcept override { return "slow"; }
  CommandMode claimed_interface() const noexcept override { return CommandMode::kTorque; }
  void configure(const ControllerConfig&) override {}
  Status activate(const JointState&, const JointCommand&) noexcept override { return Status::ok(); }
  Status update(const UpdateInput& in, JointCommand& cmd) noexcept override {
    if (first_) {
      first_ = false;
      const double until = now_s() + busy_s_;
      while (now_s() < until) {
      }
    }
    cmd.mode = CommandMode::kTorque;
    cmd.dof = in.state->dof;
    return Status::ok();
  }
  void deactivate() noexcept override {}
  void cleanup() override {}

 private:
  static double now_s() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  double busy_s_;
  bool first_ = true;
};

TEST(ControlLoop, WallClockSkipsMissedDeadlinesInsteadOfBursting) {
  constexpr double kFastRateHz = 1000.0;
  auto hw = hal::MockHardware(2, {"a", "b"}, JointVector{}, false, {CommandMode::kTorque}, 1.0 / kFastRateHz);
  ControlLoop loop(hw, {kFastRateHz, ClockMode::kWallClock});
  // 3.5 periods busy: the tick ends at least 2.5 periods past its deadline, so at least
  // 2 whole deadlines are skipped beside the overrun itself.
  SlowFirstTick slow(3.5 / kFastRateHz);
  ASSERT_TRUE(loop.set_controller(&slow));
  ASSERT_TRUE(loop.run_ticks(1));
  EXPECT_GE(loop.overruns(), 3u);
  EXPECT_GE(loop.time_s(), 3.0 / kFastRateHz - 1e-12);
  EXPECT_EQ(loop.ticks_done(), 1u);
}

}  // namespace
}  // namespace purkinje
