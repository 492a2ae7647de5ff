// The periodic loop: HAL read -> reference -> controller update -> HAL write, once per tick.
// Wall-clock mode sleeps to absolute CLOCK_MONOTONIC deadlines; lockstep mode lets a
// backend that steps_time() advance time, so a simulation runs as fast as it can.
// Controllers switch at a tick boundary while the loop runs (request_switch), a faulty
// controller gives way to a fallback in the tick it faults, and every command passes the
// CommandGuard (see command_guard.hpp for the torque-step bound) before HAL write.
// Stale state (a read() that returns Status::stale) does not stop the loop: it suspends the
// controller and holds; when fresh state returns it holds where the arm then is until told
// to resume (set_controller or a switch), so the arm never snaps to a reference that moved on.
#pragma once

#include <atomic>
#include <cstdint>

#include "purkinje/hal_api/hardware_interface.hpp"
#include "purkinje/lockfree/latest_value.hpp"
#include "purkinje/lockfree/spsc_ring.hpp"
#include "purkinje/loop/command_guard.hpp"
#include "purkinje/loop/switch_event.hpp"
#include "purkinje/loop/tick_stats.hpp"
#include "purkinje/loop/torque_hold.hpp"
#include "purkinje/plugin_api/controller_interface.hpp"

namespace purkinje {

enum class ClockMode : std::uint8_t { kWallClock, kLockstep };

struct LoopConfig {
  double rate_hz = 500.0;
  ClockMode clock = ClockMode::kLockstep;
  // Wall clock: this many late ticks in a row hand the controller to the fallback, as a
  // fault does (0: never). One long preemption makes one late tick, not a row of them.
  std::uint32_t overrun_fault_ticks = 10;
};

// Fixed-size record of one tick: telemetry (RT -> logger) and per-tick observers.
struct TickRecord {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  JointState state;
  JointReference reference;
  JointCommand command;
  double compute_us = 0.0;  // CLOCK_MONOTONIC time of read+update+write (vDSO, no syscall)
  // The HAL had no fresh state: `state` is whatever it left, the command is the loop's hold.
  bool state_stale = false;
};

// Desired trajectory, sampled on the RT thread.
class ReferenceSource {
 public:
  virtual ~ReferenceSource() = default;
  virtual void sample(std::uint64_t tick, JointReference& out) noexcept = 0;
};

// Called on the RT thread after each tick (e.g. trial metrics); must be RT-safe.
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void on_tick(const TickRecord& record) noexcept = 0;
};

inline constexpr std::size_t kTelemetryCapacity = 1u << 14;
using TelemetryRing = SpscRing<TickRecord, kTelemetryCapacity>;

// What the loop thread publishes for other threads (a status request on the control channel).
struct LoopStatus {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t stale_ticks = 0;  // ticks held because the HAL had no fresh state
  bool state_stale = false;       // published at once when it changes
  double time_s = 0.0;
  double tick_p50_us = 0.0;
  double tick_p99_us = 0.0;
  double tick_max_us = 0.0;
};

// Publishing costs three histogram scans (a few us), so it happens every this many
// ticks, after the tick's compute time is taken, and at the end of every run.
inline constexpr std::uint64_t kStatusPeriodTicks = 128;

class ControlLoop {
 public:
  // Off-RT. Throws ConfigError on a rate that is not positive and finite.
  ControlLoop(HardwareInterface& hardware, const LoopConfig& config);

  // Off-RT, between runs. Null reference holds the present position.
  void set_reference(ReferenceSource* reference) noexcept { reference_ = reference; }
  void set_observer(TickObserver* observer) noexcept { observer_ = observer; }
  void set_telemetry(TelemetryRing* ring) noexcept { telemetry_ = ring; }
  TickObserver* observer() const noexcept { return observer_; }
  TelemetryRing* telemetry() const noexcept { return telemetry_; }
  // Off-RT, between runs: the controller is activated on the next tick from the
  // present state and the last command (bumpless). Fails if the HAL lacks its interface.
  Status set_controller(Controller* controller) noexcept;

  // Off-RT, between runs. Throws ConfigError on a bad rate. Default: effort-limit
  // check on, no rate limit.
  void set_command_guard(const CommandGuardConfig& config);
  const CommandGuard& command_guard() const noexcept { return guard_; }

  // Off-RT, any time; `fallback` configured beforehand. It takes over in the very tick the
  // controller in charge returns an error, outputs NaN/Inf, a torque beyond its effort limit
  // or a mode the hardware lacks. Without one (or when it faults too) the loop writes its own
  // hold (present position, else the torque hold) in that tick and the run stops with the fault.
  Status set_fallback(Controller* fallback) noexcept;
  Controller* fallback() const noexcept { return fallback_.load(std::memory_order_acquire); }
  // Off-RT, between runs. With no fallback controller (or when it faults too), the loop's own
  // hold takes over and the run goes on: POSITION at the measured pose of the faulting tick,
  // the safest command a position-capable arm has, or on a torque-only arm the torque hold
  // (set_torque_hold). Fails when the HAL offers no position mode and no torque hold is set.
  Status set_hold_fallback(bool enabled) noexcept;
  bool hold_fallback() const noexcept { return hold_fallback_; }
  // Off-RT, between runs; `hold` outlives the loop's use of it, null removes it. On an arm
  // without position mode every hold of the loop (fault, stale state, e-stop) commands this
  // torque instead of zero torque. Ignored where the HAL offers position mode.
  void set_torque_hold(TorqueHold* hold) noexcept { torque_hold_ = hold; }
  // True when the loop can hold the arm up by itself: position mode, or a torque hold.
  bool can_hold() const noexcept;

  // Off-RT, from one thread at a time, also while another thread runs the loop; `next`
  // configured beforehand. At the start of the next tick `next` is activated from the
  // present state and the last command, then the old controller deactivated (it keeps its
  // state); if `next` refuses to activate, the old one stays in charge. Either way an event
  // is recorded. Fails when a request is still pending or the HAL lacks its interface.
  Status request_switch(Controller* next) noexcept;
  // Any thread. True until the loop has acted on the last request.
  bool switch_pending() const noexcept { return pending_.load(std::memory_order_acquire) != nullptr; }
  // Loop thread, or between runs. True after a stale episode on a position-capable arm: fresh
  // state returned and the loop holds the pose it found, the controller in charge suspended,
  // until set_controller() or a switch says who goes on (the app re-approaches first).
  bool awaiting_resume() const noexcept { return awaiting_resume_; }
  // Any thread. The controller in charge; null when the loop holds by itself. A controller
  // that is neither in charge, pending nor the fallback is never touched by the loop again,
  // so the non-RT side may clean it up or unload it.
  Controller* active_controller() const noexcept { return in_charge_.load(std::memory_order_acquire); }

  // One non-RT reader. Switches and faults, oldest first.
  bool pop_event(SwitchEvent& out) noexcept { return events_.try_pop(out); }
  // One non-RT reader. False until the loop first published (see kStatusPeriodTicks).
  bool load_status(LoopStatus& out) noexcept {
    published_.load(out);
    return published_.has_value();
  }

  // Runs `ticks` ticks on the calling thread (stops early on request_stop or on a HAL or
  // controller error, which it returns). A stop request is consumed by the run it ends.
  // A stale read is no error: the loop deactivates the controller in charge (it stays in
  // charge, suspended), records a kStaleState event and writes its hold every tick: position
  // at the last good position when the HAL offers position mode, else the torque hold at it
  // (set_torque_hold; without one zero torque, which lets gravity act),
  // and nothing at all (kNone) before any state arrived. Pending switches wait. The first
  // fresh read records kStateRestored; on a position-capable arm the loop then holds the
  // present pose (awaiting_resume()) until a switch or set_controller() says who goes on;
  // on a torque-only arm, and for the first state ever, the controller is re-activated from
  // that state and the hold command, as at a switch.
  // Overrun fault (wall clock, see LoopConfig::overrun_fault_ticks): the controller in charge
  // is deactivated and the fallback, else the loop's hold, takes over; the run goes on.
  Status run_ticks(std::uint64_t ticks) noexcept;
  // Any thread, also a signal handler.
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  // Any thread. Emergency stop: at the start of the next tick the controller in charge is
  // deactivated and the loop writes its hold (present position, else the torque hold) from then
  // on; switches, faults and set_controller no longer put any controller in charge.
  void request_estop() noexcept { estop_requested_.store(true, std::memory_order_release); }
  // Any thread. True once a tick has latched the e-stop.
  bool estopped() const noexcept { return estop_latched_.load(std::memory_order_acquire); }
  // The tick that latched it (valid once estopped()).
  std::uint64_t estop_tick() const noexcept { return estop_tick_.load(std::memory_order_acquire); }

  std::uint64_t ticks_done() const noexcept { return tick_; }
  // Loop time of the next tick: ticks times the period, plus skipped wall-clock periods.
  double time_s() const noexcept { return static_cast<double>(periods_) * period_s_; }
  double period_s() const noexcept { return period_s_; }
  std::uint64_t overruns() const noexcept { return overruns_; }
  std::uint64_t stale_ticks() const noexcept { return stale_ticks_; }
  bool state_stale() const noexcept { return stale_; }
  std::uint64_t telemetry_dropped() const noexcept { return dropped_; }
  const TickStats& stats() const noexcept { return stats_; }
  void reset_stats() noexcept { stats_.reset(); }
  const JointCommand& last_command() const noexcept { return command_; }

 private:
  Status tick_once() noexcept;
  Status control_tick(const JointState& state) noexcept;
  void hold_while_stale(const char* why) noexcept;
  void latch_estop(const JointVector* position_rad) noexcept;
  void restore_from_stale(const JointState& state) noexcept;
  void count_lateness(bool late) noexcept;
  void take_pending_switch(const JointState& state) noexcept;
  Status compute_command(const JointState& state, const JointReference& reference) noexcept;
  void hand_over(Controller& failed, SwitchKind kind, const char* detail, const JointState& state) noexcept;
  void record_event(SwitchKind kind, const char* from, const char* to, const char* detail) noexcept;
  void publish_status() noexcept;
  void hold_command(const JointVector& position_rad, const JointState* state) noexcept;
  Status run_lockstep(std::uint64_t ticks) noexcept;
  Status run_wall_clock(std::uint64_t ticks) noexcept;

  HardwareInterface& hardware_;
  LoopConfig config_;
  double period_s_;
  Controller* controller_ = nullptr;
  bool needs_activate_ = false;
  bool active_ = false;
  ReferenceSource* reference_ = nullptr;
  TickObserver* observer_ = nullptr;
  TelemetryRing* telemetry_ = nullptr;
  std::atomic<bool> stop_{false};
  std::uint64_t tick_ = 0;
  std::uint64_t periods_ = 0;  // ticks plus skipped wall-clock periods
  std::uint64_t overruns_ = 0;
  std::uint64_t dropped_ = 0;
  TickStats stats_;
  TickRecord record_;
  JointCommand command_;    // the command last written
  JointCommand candidate_;  // this tick's command until the guard passes it
  CommandGuard guard_;
  TorqueHold* torque_hold_ = nullptr;
  std::atomic<Controller*> fallback_{nullptr};
  std::atomic<Controller*> pending_{nullptr};
  std::atomic<Controller*> in_charge_{nullptr};
  SwitchEventRing events_;
  std::uint64_t events_dropped_ = 0;
  LatestValue<LoopStatus> published_;
  bool have_state_ = false;
  bool hold_fallback_ = false;
  bool awaiting_resume_ = false;
  bool stale_after_state_ = false;  // this stale episode began after a good state
  JointVector hold_position_rad_{};
  JointVector last_good_position_rad_{};  // of the last fresh read
  bool stale_ = false;
  std::uint64_t stale_ticks_ = 0;
  std::uint32_t late_in_row_ = 0;
  std::int64_t next_deadline_ns_ = 0;
  std::atomic<bool> estop_requested_{false};
  std::atomic<bool> estop_latched_{false};
  std::atomic<std::uint64_t> estop_tick_{0};
};

}  // namespace purkinje
