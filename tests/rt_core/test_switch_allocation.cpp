// 100 swaps in a running loop allocate nothing on the loop thread: the real hold and
// position plugins and a test controller, the fallback and the rate limiter armed.
// Also reports (does not assert) the switch tick's compute time beside the others'.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "alloc_guard.hpp"
#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/plugin_loader.hpp"
#include "switch_test_controllers.hpp"

namespace purkinje {
namespace {

using test::AllocationGuard;

constexpr double kRateHz = 500.0;
constexpr double kPeriodS = 1.0 / kRateHz;
constexpr double kTorqueRateNmS = 1000.0;  // libfranka's kMaxTorqueRate
constexpr int kSwaps = 100;
constexpr std::uint64_t kTicksBetweenSwaps = 20;
const std::vector<std::string> kNames = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
const JointVector kLimitsNm = {50, 50, 50, 50, 15, 15, 15};  // Baxter's joint effort limits

// Compute time and command of every tick, into memory sized beforehand.
class TickLog final : public TickObserver {
 public:
  explicit TickLog(std::size_t ticks) {
    compute_us.reserve(ticks);
    commands.reserve(ticks);
  }
  void on_tick(const TickRecord& r) noexcept override {
    if (compute_us.size() == compute_us.capacity()) return;
    compute_us.push_back(r.compute_us);
    commands.push_back(r.command);
  }
  std::vector<double> compute_us;
  std::vector<JointCommand> commands;
};

struct Rig {
  Rig()
      : hw(kNames.size(), kNames, kLimitsNm, true, {CommandMode::kPosition, CommandMode::kTorque}, kPeriodS),
        hold(LoadedController::load("hold", {PURKINJE_TEST_PLUGIN_DIR})),
        position(LoadedController::load("position", {PURKINJE_TEST_PLUGIN_DIR})),
        loop(hw, {kRateHz, ClockMode::kLockstep}) {
    JointState start;
    start.position_rad = {0.1, -0.5, 0.0, 1.2, 0.0, 0.6, 0.0};
    hw.set_state(start);
    ControllerConfig config;
    config.dof = kNames.size();
    config.period_s = kPeriodS;
    config.joint_names = kNames;
    config.effort_limit_nm = kLimitsNm;
    hold.configure(config);
    position.configure(config);
    loop.set_command_guard({kTorqueRateNmS, true});
    EXPECT_TRUE(loop.set_fallback(&hold.controller()));
    EXPECT_TRUE(loop.set_controller(&hold.controller()));
  }
  // hold -> position -> constant -> hold ...: torque to position and back, torque to torque.
  Controller* next(int swap) {
    Controller* cycle[] = {&position.controller(), &constant, &hold.controller()};
    return cycle[swap % 3];
  }

  hal::MockHardware hw;
  LoadedController hold;
  LoadedController position;
  // 8 N m against hold's 0 N m at rest: a raw step of 8 N m at each swap, 4x the bound.
  test::ConstantTorque constant{"constant", 8.0};
  ControlLoop loop;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(SwitchRtPath, HundredSwapsInALockstepRunAllocateNothing) {
  Rig rig;
  const std::uint64_t total_ticks = (kSwaps + 1) * kTicksBetweenSwaps;
  TickLog log(total_ticks);
  rig.loop.set_observer(&log);
  std::vector<SwitchEvent> events;
  events.reserve(kSwaps + 1);

  std::uint64_t allocations = 0;
  bool all_ok = true;
  {
    AllocationGuard guard;
    for (int swap = 0; swap < kSwaps; ++swap) {
      all_ok = all_ok && rig.loop.run_ticks(kTicksBetweenSwaps).is_ok();
      all_ok = all_ok && rig.loop.request_switch(rig.next(swap)).is_ok();
      SwitchEvent e;
      while (rig.loop.pop_event(e)) events.push_back(e);
    }
    all_ok = all_ok && rig.loop.run_ticks(kTicksBetweenSwaps).is_ok();
    SwitchEvent e;
    while (rig.loop.pop_event(e)) events.push_back(e);
    allocations = guard.allocations();
  }
  ASSERT_TRUE(all_ok);
  EXPECT_EQ(allocations, 0u);
  ASSERT_EQ(events.size(), static_cast<std::size_t>(kSwaps));
  for (int swap = 0; swap < kSwaps; ++swap) {
    EXPECT_EQ(events[swap].kind, SwitchKind::kSwitched);
    EXPECT_EQ(events[swap].tick, (swap + 1) * kTicksBetweenSwaps);
    EXPECT_STREQ(events[swap].to, rig.next(swap)->name());
  }
  EXPECT_EQ(rig.loop.active_controller(), rig.next(kSwaps - 1));

  // The bound: 1000 N m/s * 2 ms = 2 N m per tick between torque-mode ticks.
  ASSERT_EQ(log.commands.size(), total_ticks);
  double largest_step_nm = 0.0;
  for (std::size_t k = 1; k < log.commands.size(); ++k) {
    const JointCommand& now = log.commands[k];
    const JointCommand& before = log.commands[k - 1];
    if (now.mode == CommandMode::kTorque && before.mode == CommandMode::kTorque)
      for (std::size_t j = 0; j < now.dof; ++j)
        largest_step_nm = std::max(largest_step_nm, std::abs(now.torque_nm[j] - before.torque_nm[j]));
  }
  EXPECT_LE(largest_step_nm, kTorqueRateNmS * kPeriodS + 1e-12);
  EXPECT_NEAR(largest_step_nm, kTorqueRateNmS * kPeriodS, 1e-12);  // the limiter, not luck, held it

  std::vector<double> switch_us, other_us;
  for (std::uint64_t k = 0; k < log.compute_us.size(); ++k)
    (k > 0 && k % kTicksBetweenSwaps == 0 && k < total_ticks ? switch_us : other_us).push_back(log.compute_us[k]);
  const double switch_max = *std::max_element(switch_us.begin(), switch_us.end());
  const double other_max = *std::max_element(other_us.begin(), other_us.end());
  std::printf("[ report ] %zu switch ticks: median %.3f us, max %.3f us; %zu other ticks: median %.3f us, max %.3f us; "
              "largest torque step %.3f N m (bound %.3f)\n",
              switch_us.size(), median(switch_us), switch_max, other_us.size(), median(other_us), other_max,
              largest_step_nm, kTorqueRateNmS * kPeriodS);
  RecordProperty("switch_tick_median_us", std::to_string(median(switch_us)));
  RecordProperty("other_tick_median_us", std::to_string(median(other_us)));
  RecordProperty("largest_torque_step_nm", std::to_string(largest_step_nm));
}

TEST(SwitchRtPath, SwapsRequestedFromAnotherThreadAllocateNothingOnTheLoopThread) {
  Rig rig;
  std::atomic<std::uint64_t> loop_allocations{~0ull};
  std::atomic<bool> loop_ok{false};
  std::atomic<bool> started{false};
  std::thread loop_thread([&] {
    AllocationGuard guard;
    started.store(true);
    // Runs until the requesting thread stops it.
    loop_ok.store(rig.loop.run_ticks(~0ull).is_ok());
    loop_allocations.store(guard.allocations());
  });
  while (!started.load()) std::this_thread::yield();

  int requested = 0;
  for (int swap = 0; swap < kSwaps; ++swap) {
    while (rig.loop.switch_pending()) std::this_thread::yield();
    if (rig.loop.request_switch(rig.next(swap))) ++requested;
  }
  while (rig.loop.switch_pending()) std::this_thread::yield();
  rig.loop.request_stop();
  loop_thread.join();

  EXPECT_EQ(requested, kSwaps);
  EXPECT_TRUE(loop_ok.load());
  EXPECT_EQ(loop_allocations.load(), 0u);
  EXPECT_EQ(rig.loop.active_controller(), rig.next(kSwaps - 1));
  int switched = 0;
  SwitchEvent e;
  while (rig.loop.pop_event(e)) switched += e.kind == SwitchKind::kSwitched ? 1 : 0;
  LoopStatus status;
  ASSERT_TRUE(rig.loop.load_status(status));
  // The ring holds 64 events; the rest are counted as dropped, none lost silently.
  EXPECT_EQ(static_cast<std::uint64_t>(switched) + status.events_dropped, static_cast<std::uint64_t>(kSwaps));
}

}  // namespace
}  // namespace purkinje
