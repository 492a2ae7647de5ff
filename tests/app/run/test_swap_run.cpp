// Swapping controllers during lockstep runs of the circle, in-process, composed as the app
// composes a run (ControllerFactory, ControllerManager, the task's reference):
// - on the mock HAL with the cerebellum at FULL size (the Simbody backend's write() allocates
//   inside Simbody, a few allocations an evaluation, so it cannot show a zero): 100 swaps
//   cerebellar <-> position, plus hold, allocate nothing on the loop thread;
// - on the Simbody arm: every torque step, at a switch or not, stays within the guard's bound
//   (rate x period) and no switch faults, with the real arm's measured torque after position mode.
// Both report (do not assert) the switch ticks' compute time beside the others'.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "config/task_config.hpp"
#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/controller_manager.hpp"
#include "purkinje/sim/simbody_arm.hpp"
#include "run/controller_factory.hpp"
#include "trial/trajectory.hpp"
#include "trial/trial_order.hpp"
#include "trial/trial_reference.hpp"

namespace purkinje::app {
namespace {

const std::string kCircle = std::string(PURKINJE_SOURCE_DIR) + "/config/tasks/circle.yaml";
constexpr double kTorqueRateNmS = kDefaultMaxTorqueRateNmS;  // the app's default, libfranka's bound

// Every tick's compute time, command and measured torque, into memory sized beforehand.
class TickLog final : public TickObserver {
 public:
  explicit TickLog(std::size_t ticks) { records.reserve(ticks); }
  void on_tick(const TickRecord& r) noexcept override {
    if (records.size() < records.capacity()) records.push_back({r.compute_us, r.command, r.state.effort_nm});
  }
  struct Entry {
    double compute_us;
    JointCommand command;
    JointVector effort_nm;
  };
  std::vector<Entry> records;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The largest torque step of each torque-mode tick from where the guard counts it: the last
// torque command, or after position mode the measured torque. `at_switch` marks switch ticks.
struct Steps {
  double largest_nm = 0.0;
  double largest_at_switch_nm = 0.0;
};

Steps torque_steps(const std::vector<TickLog::Entry>& log, const std::vector<bool>& at_switch) {
  Steps s;
  for (std::size_t k = 1; k < log.size(); ++k) {
    const JointCommand& now = log[k].command;
    if (now.mode != CommandMode::kTorque) continue;
    const JointCommand& before = log[k - 1].command;
    const JointVector& from = before.mode == CommandMode::kTorque ? before.torque_nm : log[k].effort_nm;
    for (std::size_t j = 0; j < now.dof; ++j) {
      const double step = std::abs(now.torque_nm[j] - from[j]);
      s.largest_nm = std::max(s.largest_nm, step);
      if (at_switch[k]) s.largest_at_switch_nm = std::max(s.largest_at_switch_nm, step);
    }
  }
  return s;
}

void report_ticks(const char* what, const std::vector<TickLog::Entry>& log, const std::vector<SwitchEvent>& events,
                  const std::vector<bool>& at_switch, const Steps& steps) {
  std::vector<double> switch_us, other_us;
  for (std::size_t k = 0; k < log.size(); ++k) (at_switch[k] ? switch_us : other_us).push_back(log[k].compute_us);
  // The cerebellum's activate resets its network's activity (weights kept): the dearest hand-over.
  for (const char* to : {"cerebellar", "position", "hold"}) {
    std::vector<double> us;
    for (const SwitchEvent& e : events)
      if (e.tick < log.size() && std::string(e.to) == to) us.push_back(log[e.tick].compute_us);
    // The other ticks this controller was in charge of, for comparison.
    std::vector<double> in_charge_us;
    for (std::size_t i = 0; i < events.size(); ++i)
      if (std::string(events[i].to) == to)
        for (std::size_t k = events[i].tick + 1; k < log.size() && (i + 1 == events.size() || k < events[i + 1].tick); ++k)
          in_charge_us.push_back(log[k].compute_us);
    if (!us.empty())
      std::printf("[ report ] %s: switch to %s: %zu ticks, median %.1f us, max %.1f us; its other ticks median %.1f us\n",
                  what, to, us.size(), median(us), *std::max_element(us.begin(), us.end()), median(in_charge_us));
  }
  std::printf("[ report ] %s: %zu switch ticks median %.1f us max %.1f us; %zu other ticks median %.1f us max %.1f us; "
              "largest torque step %.3f N m (at a switch %.3f; bound %.3f)\n",
              what, switch_us.size(), median(switch_us), *std::max_element(switch_us.begin(), switch_us.end()),
              other_us.size(), median(other_us), *std::max_element(other_us.begin(), other_us.end()),
              steps.largest_nm, steps.largest_at_switch_nm, kTorqueRateNmS * 0.002);
  ::testing::Test::RecordProperty("switch_tick_median_us", std::to_string(median(switch_us)));
  ::testing::Test::RecordProperty("other_tick_median_us", std::to_string(median(other_us)));
  ::testing::Test::RecordProperty("largest_torque_step_nm", std::to_string(steps.largest_nm));
}

// The circle task's controllers on `hardware`, composed as run_command.cpp does.
struct SwapRun {
  explicit SwapRun(HardwareInterface& hw)
      : task(load_task(kCircle)),
        trajectory(make_trajectory(task.position_path, task.velocity_path, task.sample_period_s,
                                   task.samples_per_trial, task.segments, task.arm.joints.size())),
        reference(trajectory, trial_segments(task.order, task.segments, 3, task.seed)),
        loop(hw, {1.0 / task.sample_period_s, ClockMode::kLockstep}),
        manager(loop) {
    const ControllerFactory factory(task, base_controller_config(hw, task, trajectory));
    for (const char* name : {"cerebellar", "position", "hold"}) manager.add(factory.make(name));
    cerebellar = manager.find("cerebellar");
    position = manager.find("position");
    hold = manager.find("hold");
    loop.set_command_guard({kTorqueRateNmS, true});
    manager.set_fallback("hold");
    EXPECT_TRUE(loop.set_controller(cerebellar));
    loop.set_reference(&reference);
  }
  // cerebellar -> position -> cerebellar -> hold -> cerebellar ...: torque to position and back,
  // torque to torque.
  Controller* target(int swap) const { return swap % 2 == 1 ? cerebellar : swap % 4 == 0 ? position : hold; }

  TaskConfig task;
  Trajectory trajectory;
  TrialReference reference;
  ControlLoop loop;
  ControllerManager manager;
  Controller* cerebellar = nullptr;
  Controller* position = nullptr;
  Controller* hold = nullptr;
};

// Three trials with a switch every `spacing` ticks, the first at tick `spacing`; returns the
// switch ticks. Only RT-safe calls between the runs: the caller may count allocations around it.
struct SwapOutcome {
  bool all_ok = true;
  int requested = 0;
  std::vector<SwitchEvent> events;
};

void run_swaps(SwapRun& run, int swaps, std::uint64_t spacing, std::uint64_t trials, SwapOutcome& out) {
  const std::uint64_t ticks = run.task.samples_per_trial;
  for (std::uint64_t trial = 0; trial < trials; ++trial) {
    run.reference.begin_trial(trial, run.loop.ticks_done());
    for (std::uint64_t done = 0; done < ticks; done += spacing) {
      out.all_ok = out.all_ok && run.loop.run_ticks(std::min(spacing, ticks - done)).is_ok();
      if (out.requested < swaps && run.loop.ticks_done() < trials * ticks) {
        out.all_ok = out.all_ok && run.loop.request_switch(run.target(out.requested)).is_ok();
        ++out.requested;
      }
      SwitchEvent e;
      while (run.loop.pop_event(e) && out.events.size() < out.events.capacity()) out.events.push_back(e);
    }
  }
}

std::vector<bool> switch_ticks(const std::vector<SwitchEvent>& events, std::size_t ticks) {
  std::vector<bool> at(ticks, false);
  for (const SwitchEvent& e : events)
    if (e.tick < ticks) at[e.tick] = true;
  return at;
}

TEST(SwapRun, HundredSwapsWithTheFullCerebellumAllocateNothingOnTheLoopThread) {
  // The Simbody arm only lends its joint names and URDF effort limits to the mock.
  const TaskConfig task = load_task(kCircle);
  const sim::SimbodyArm arm(task.arm);
  hal::MockHardware hw(arm.dof(), arm.joint_names(), arm.effort_limit_nm(), true,
                       {CommandMode::kPosition, CommandMode::kTorque}, task.sample_period_s);
  SwapRun run(hw);
  {
    JointState start;
    start.dof = hw.dof();
    start.position_rad = run.trajectory.sample(0, 0).position_rad;
    hw.set_state(start);
  }
  constexpr int kSwaps = 100;
  constexpr std::uint64_t kSpacing = 25, kTrials = 3;  // 100 swaps in the first 2500 of 3000 ticks
  const std::size_t total = kTrials * run.task.samples_per_trial;
  TickLog log(total);
  run.loop.set_observer(&log);
  SwapOutcome out;
  out.events.reserve(2 * kSwaps);

  std::uint64_t allocations = 0;
  {
    test::AllocationGuard guard;
    run_swaps(run, kSwaps, kSpacing, kTrials, out);
    allocations = guard.allocations();
  }
  ASSERT_TRUE(out.all_ok);
  EXPECT_EQ(allocations, 0u);
  ASSERT_EQ(out.requested, kSwaps);
  ASSERT_EQ(out.events.size(), static_cast<std::size_t>(kSwaps));
  for (int i = 0; i < kSwaps; ++i) {
    EXPECT_EQ(out.events[i].kind, SwitchKind::kSwitched) << i << ": " << out.events[i].detail;
    EXPECT_EQ(out.events[i].tick, (i + 1) * kSpacing);
    EXPECT_STREQ(out.events[i].to, run.target(i)->name());
  }
  EXPECT_EQ(run.manager.active_name(), run.target(kSwaps - 1)->name());

  ASSERT_EQ(log.records.size(), total);
  const std::vector<bool> at = switch_ticks(out.events, total);
  const Steps steps = torque_steps(log.records, at);
  const double bound_nm = kTorqueRateNmS * run.task.sample_period_s;
  EXPECT_LE(steps.largest_nm, bound_nm + 1e-12);
  EXPECT_LE(steps.largest_at_switch_nm, bound_nm + 1e-12);
  report_ticks("mock HAL, full cerebellum", log.records, out.events, at, steps);
}

TEST(SwapRun, OnTheSimulatedArmEveryTorqueStepStaysWithinTheBound) {
  const TaskConfig task = load_task(kCircle);
  sim::SimbodyArm arm(task.arm);
  SwapRun run(arm);
  arm.reset(run.trajectory.sample(0, 0).position_rad);
  constexpr int kSwaps = 50;
  constexpr std::uint64_t kSpacing = 50, kTrials = 3;  // 50 swaps in the first 2500 of 3000 ticks
  const std::size_t total = kTrials * run.task.samples_per_trial;
  TickLog log(total);
  run.loop.set_observer(&log);
  SwapOutcome out;
  out.events.reserve(4 * kSwaps);
  run_swaps(run, kSwaps, kSpacing, kTrials, out);

  ASSERT_TRUE(out.all_ok);
  // Every switch took over: no fault (NaN, over-effort) and no refusal at a hand-over.
  ASSERT_EQ(out.events.size(), static_cast<std::size_t>(kSwaps));
  for (const SwitchEvent& e : out.events) EXPECT_EQ(e.kind, SwitchKind::kSwitched) << e.detail;
  ASSERT_EQ(log.records.size(), total);
  const std::vector<bool> at = switch_ticks(out.events, total);
  const Steps steps = torque_steps(log.records, at);
  const double bound_nm = kTorqueRateNmS * run.task.sample_period_s;
  EXPECT_LE(steps.largest_nm, bound_nm + 1e-12);
  EXPECT_LE(steps.largest_at_switch_nm, bound_nm + 1e-12);
  report_ticks("Simbody arm", log.records, out.events, at, steps);
}

}  // namespace
}  // namespace purkinje::app
