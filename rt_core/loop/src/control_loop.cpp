#include "purkinje/loop/control_loop.hpp"

#include "purkinje/types/error.hpp"

#include <cerrno>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <string>

namespace purkinje {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

// CLOCK_MONOTONIC is served by the vDSO: no system call.
std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  // An absolute deadline survives a signal: sleep again to the same instant.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

double checked_period_s(const LoopConfig& config) {
  if (!(std::isfinite(config.rate_hz) && config.rate_hz > 0.0))
    throw ConfigError("control loop: rate_hz: expected a positive number, got " +
                                std::to_string(config.rate_hz));
  return 1.0 / config.rate_hz;
}

SwitchKind to_switch_kind(CommandFault fault) noexcept {
  switch (fault) {
    case CommandFault::kNonFinite: return SwitchKind::kNonFinite;
    case CommandFault::kOverEffort: return SwitchKind::kOverEffort;
    case CommandFault::kBadCommand:
    case CommandFault::kNone: break;
  }
  return SwitchKind::kBadCommand;
}

const char* name_of(const Controller* controller) noexcept {
  return controller != nullptr ? controller->name() : kLoopHoldName;
}

}  // namespace

ControlLoop::ControlLoop(HardwareInterface& hardware, const LoopConfig& config)
    : hardware_(hardware), config_(config), period_s_(checked_period_s(config)) {
  command_.dof = hardware_.dof();
  guard_.configure(CommandGuardConfig{}, hardware_, period_s_);
}

void ControlLoop::set_command_guard(const CommandGuardConfig& config) {
  guard_.configure(config, hardware_, period_s_);
}

Status ControlLoop::set_fallback(Controller* fallback) noexcept {
  if (fallback != nullptr && !hardware_.supports(fallback->claimed_interface()))
    return Status::error("fallback claims a command interface the hardware does not offer");
  fallback_.store(fallback, std::memory_order_release);
  return Status::ok();
}

bool ControlLoop::can_hold() const noexcept {
  return hardware_.supports(CommandMode::kPosition) || torque_hold_ != nullptr;
}

Status ControlLoop::set_hold_fallback(bool enabled) noexcept {
  if (enabled && !can_hold())
    return Status::error("hold fallback: the hardware offers no position mode and no torque hold is set");
  hold_fallback_ = enabled;
  return Status::ok();
}

Status ControlLoop::request_switch(Controller* next) noexcept {
  if (next == nullptr) return Status::error("switch: no controller given");
  if (!hardware_.supports(next->claimed_interface()))
    return Status::error("switch: the controller claims a command interface the hardware does not offer");
  Controller* expected = nullptr;
  if (!pending_.compare_exchange_strong(expected, next, std::memory_order_acq_rel))
    return Status::error("switch: the previous switch has not taken effect yet");
  return Status::ok();
}

Status ControlLoop::set_controller(Controller* controller) noexcept {
  if (config_.clock == ClockMode::kLockstep && !hardware_.steps_time())
    return Status::error("lockstep clock needs a hardware backend that steps time");
  if (controller != nullptr && !hardware_.supports(controller->claimed_interface()))
    return Status::error("controller claims a command interface the hardware does not offer");
  if (controller_ != nullptr && active_) controller_->deactivate();
  active_ = false;
  awaiting_resume_ = false;
  if (estopped()) controller = nullptr;  // the e-stop holds until the run ends
  controller_ = controller;
  needs_activate_ = controller != nullptr;
  in_charge_.store(controller, std::memory_order_release);
  // Without a controller the loop holds where the arm is when the run resumes.
  if (controller == nullptr) have_state_ = false;
  return Status::ok();
}

void ControlLoop::hold_command(const JointVector& position_rad, const JointState* state) noexcept {
  candidate_ = JointCommand{};  // nothing of a faulty command survives, not even in the unused fields
  candidate_.dof = hardware_.dof();
  if (hardware_.supports(CommandMode::kPosition)) {
    candidate_.mode = CommandMode::kPosition;
    candidate_.position_rad = position_rad;
    return;
  }
  candidate_.mode = CommandMode::kTorque;
  candidate_.torque_nm.fill(0.0);
  if (torque_hold_ != nullptr) torque_hold_->hold_torque_nm(position_rad, state, candidate_.torque_nm);
}

void ControlLoop::record_event(SwitchKind kind, const char* from, const char* to, const char* detail) noexcept {
  SwitchEvent event;
  event.tick = tick_;
  event.kind = kind;
  copy_text(event.from, from);
  copy_text(event.to, to);
  copy_text(event.detail, detail);
  if (!events_.try_push(event)) ++events_dropped_;
}

// The controller gives way to the loop's hold at the position the arm is at now, for good.
// Before any state arrived there is no position to hold: the first fresh read gives it.
void ControlLoop::latch_estop(const JointVector* position_rad) noexcept {
  if (controller_ != nullptr && active_) controller_->deactivate();
  active_ = false;
  needs_activate_ = false;
  awaiting_resume_ = false;
  controller_ = nullptr;
  in_charge_.store(nullptr, std::memory_order_release);
  if (position_rad != nullptr) {
    hold_position_rad_ = *position_rad;
    have_state_ = true;
  }
  estop_tick_.store(tick_, std::memory_order_release);
  estop_latched_.store(true, std::memory_order_release);
}

// Activate first, deactivate after: a refusing controller leaves the old one in charge.
void ControlLoop::take_pending_switch(const JointState& state) noexcept {
  Controller* next = pending_.load(std::memory_order_acquire);
  if (next == nullptr) return;
  Controller* previous = controller_;
  if (estopped()) {
    record_event(SwitchKind::kActivateFailed, kLoopHoldName, next->name(), "emergency stop latched");
  } else if (next != previous || awaiting_resume_) {  // a switch to the held controller resumes it
    const Status status = next->activate(state, command_);
    if (!status) {
      record_event(SwitchKind::kActivateFailed, previous != nullptr ? previous->name() : "", next->name(),
                   status.message);
    } else {
      if (previous != nullptr && active_) previous->deactivate();
      record_event(SwitchKind::kSwitched, previous != nullptr ? previous->name() : "", next->name(), "");
      controller_ = next;
      active_ = true;
      needs_activate_ = false;
      awaiting_resume_ = false;
      in_charge_.store(next, std::memory_order_release);
    }
  }
  // Cleared last, so "not pending" means the loop is done with the request either way.
  pending_.store(nullptr, std::memory_order_release);
}

void ControlLoop::hand_over(Controller& failed, SwitchKind kind, const char* detail, const JointState& state) noexcept {
  if (active_) failed.deactivate();
  active_ = false;
  Controller* fallback = fallback_.load(std::memory_order_acquire);
  Controller* next = fallback != &failed ? fallback : nullptr;
  record_event(kind, failed.name(), name_of(next), detail);
  controller_ = next;
  needs_activate_ = next != nullptr;
  if (next == nullptr) hold_position_rad_ = state.position_rad;
  in_charge_.store(next, std::memory_order_release);
}

// Leaves the command to write in candidate_. Returns the fault no fallback could take.
Status ControlLoop::compute_command(const JointState& state, const JointReference& reference) noexcept {
  const UpdateInput input{time_s(), period_s_, &state, &reference};
  while (controller_ != nullptr) {
    Controller& controller = *controller_;
    SwitchKind kind = SwitchKind::kActivateFailed;
    Status status = Status::ok();
    if (needs_activate_) {
      status = controller.activate(state, command_);
      needs_activate_ = false;
      active_ = status.is_ok();
    }
    if (status) {
      kind = SwitchKind::kUpdateError;
      candidate_ = command_;  // a controller may build on the command it sent last
      status = controller.update(input, candidate_);
      if (status) {
        const char* reason = "";
        const CommandFault fault = guard_.check(candidate_, reason);
        if (fault == CommandFault::kNone) return Status::ok();
        kind = to_switch_kind(fault);
        status = Status::error(reason);
      }
    }
    hand_over(controller, kind, status.message, state);
    if (controller_ == nullptr) {
      hold_command(hold_position_rad_, &state);
      return hold_fallback_ ? Status::ok() : status;
    }
  }
  hold_command(hold_position_rad_, &state);
  return Status::ok();
}

void ControlLoop::publish_status() noexcept {
  LoopStatus status;
  status.ticks = tick_;
  status.overruns = overruns_;
  status.telemetry_dropped = dropped_;
  status.events_dropped = events_dropped_;
  status.stale_ticks = stale_ticks_;
  status.state_stale = stale_;
  status.time_s = time_s();
  status.tick_p50_us = stats_.percentile(50.0);
  status.tick_p99_us = stats_.percentile(99.0);
  status.tick_max_us = stats_.max_us();
  published_.store(status);
}

// The controller stays in charge, suspended: it keeps its state and nobody may unload it.
void ControlLoop::hold_while_stale(const char* why) noexcept {
  if (!stale_) {
    stale_ = true;
    stale_after_state_ = have_state_;
    if (controller_ != nullptr && active_) controller_->deactivate();
    active_ = false;
    needs_activate_ = controller_ != nullptr;
    record_event(SwitchKind::kStaleState, name_of(controller_), kLoopHoldName, why);
    publish_status();
  }
  ++stale_ticks_;
  if (have_state_) {
    hold_command(last_good_position_rad_, nullptr);
  } else {
    // No position known to hold: send nothing and leave the robot to its own command timeout.
    candidate_ = JointCommand{};
    candidate_.dof = hardware_.dof();
  }
}

// A position-capable arm is held where it is found (a restarted robot may be anywhere, and
// the reference moved on meanwhile): nobody resumes until told. Otherwise the suspended
// controller is re-activated by compute_command, from this tick's state.
void ControlLoop::restore_from_stale(const JointState& state) noexcept {
  stale_ = false;
  if (stale_after_state_ && controller_ != nullptr && hardware_.supports(CommandMode::kPosition)) {
    awaiting_resume_ = true;
    needs_activate_ = false;
    hold_position_rad_ = state.position_rad;
    // The hold starts at the arm, not at the stale hold: the position step counts from here.
    command_ = JointCommand{};
    command_.mode = CommandMode::kPosition;
    command_.dof = hardware_.dof();
    command_.position_rad = state.position_rad;
  }
  record_event(SwitchKind::kStateRestored, kLoopHoldName, awaiting_resume_ ? kLoopHoldName : name_of(controller_),
               awaiting_resume_ ? "holding the present pose until resumed" : "");
  publish_status();
}

Status ControlLoop::control_tick(const JointState& state) noexcept {
  if (stale_) restore_from_stale(state);
  if (!have_state_) {
    hold_position_rad_ = state.position_rad;
    have_state_ = true;
  }
  last_good_position_rad_ = state.position_rad;
  JointReference& reference = record_.reference;
  if (reference_ != nullptr) {
    reference_->sample(tick_, reference);
  } else {
    reference = JointReference{};
    reference.dof = state.dof;
    reference.position_rad = hold_position_rad_;
  }
  take_pending_switch(state);
  if (awaiting_resume_) {
    hold_command(hold_position_rad_, &state);
    return Status::ok();
  }
  return compute_command(state, reference);
}

Status ControlLoop::tick_once() noexcept {
  const std::int64_t start_ns = monotonic_ns();
  JointState& state = record_.state;

  const Status read = hardware_.read(state);
  Status fault = Status::ok();
  if (estop_requested_.load(std::memory_order_acquire) && !estopped() && (read || read.is_stale()))
    latch_estop(!read.is_stale() ? &state.position_rad : have_state_ ? &last_good_position_rad_ : nullptr);
  if (read.is_stale()) {
    hold_while_stale(read.message);
  } else if (!read) {
    return read;
  } else {
    fault = control_tick(state);
  }
  guard_.limit_rate(candidate_, command_, state);
  command_ = candidate_;

  const Status status = hardware_.write(command_);
  if (!status) return status;
  const double compute_us = static_cast<double>(monotonic_ns() - start_ns) * 1e-3;
  stats_.record(compute_us);

  record_.tick = tick_;
  record_.time_s = time_s();
  record_.command = command_;
  record_.compute_us = compute_us;
  record_.state_stale = read.is_stale();
  ++tick_;
  ++periods_;
  if (observer_ != nullptr) observer_->on_tick(record_);
  if (telemetry_ != nullptr && !telemetry_->try_push(record_)) ++dropped_;
  if (tick_ % kStatusPeriodTicks == 0) publish_status();
  return fault;
}

// A controller too slow for the period gives way like a faulty one; while the loop holds by
// itself (no controller, or stale state) there is nobody to hand over from.
void ControlLoop::count_lateness(bool late) noexcept {
  late_in_row_ = late ? late_in_row_ + 1 : 0;
  if (config_.overrun_fault_ticks == 0 || late_in_row_ < config_.overrun_fault_ticks) return;
  late_in_row_ = 0;
  if (controller_ != nullptr && active_ && !stale_ && !awaiting_resume_)
    hand_over(*controller_, SwitchKind::kOverrun, "late ticks in a row reached overrun_fault_ticks", record_.state);
}

Status ControlLoop::run_ticks(std::uint64_t ticks) noexcept {
  if (config_.clock == ClockMode::kLockstep && !hardware_.steps_time())
    return Status::error("lockstep clock needs a hardware backend that steps time");
  const Status status = config_.clock == ClockMode::kLockstep ? run_lockstep(ticks) : run_wall_clock(ticks);
  publish_status();
  return status;
}

Status ControlLoop::run_lockstep(std::uint64_t ticks) noexcept {
  for (std::uint64_t i = 0; i < ticks; ++i) {
    if (stop_.exchange(false, std::memory_order_relaxed)) break;
    const Status status = tick_once();
    if (!status) return status;
  }
  return Status::ok();
}

Status ControlLoop::run_wall_clock(std::uint64_t ticks) noexcept {
  const auto period_ns = static_cast<std::int64_t>(std::llround(period_s_ * static_cast<double>(kNsPerS)));
  // A fresh loop, or one resumed after a pause, starts now rather than catching up.
  const std::int64_t now_ns = monotonic_ns();
  if (next_deadline_ns_ == 0 || now_ns - next_deadline_ns_ > period_ns) next_deadline_ns_ = now_ns;

  for (std::uint64_t i = 0; i < ticks; ++i) {
    if (stop_.exchange(false, std::memory_order_relaxed)) break;
    sleep_until_ns(next_deadline_ns_);
    const Status status = tick_once();
    if (!status) return status;

    next_deadline_ns_ += period_ns;
    const std::int64_t late_ns = monotonic_ns() - next_deadline_ns_;
    count_lateness(late_ns > 0);
    if (late_ns > 0) {
      ++overruns_;
      // Whole periods already missed are skipped, not made up in a burst.
      const std::int64_t missed = late_ns / period_ns;
      overruns_ += static_cast<std::uint64_t>(missed);
      periods_ += static_cast<std::uint64_t>(missed);
      next_deadline_ns_ += missed * period_ns;
    }
  }
  return Status::ok();
}

}  // namespace purkinje
