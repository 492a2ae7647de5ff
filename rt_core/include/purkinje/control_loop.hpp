// The periodic loop: HAL read -> reference -> controller update -> HAL write, once per tick.
// Wall-clock mode sleeps to absolute CLOCK_MONOTONIC deadlines; lockstep mode lets a
// backend that steps_time() advance time, so a simulation runs as fast as it can.
#pragma once

#include <atomic>
#include <cstdint>

#include "purkinje/controller_interface.hpp"
#include "purkinje/hardware_interface.hpp"
#include "purkinje/spsc_ring.hpp"
#include "purkinje/tick_stats.hpp"

namespace purkinje {

enum class ClockMode : std::uint8_t { kWallClock, kLockstep };

struct LoopConfig {
  double rate_hz = 500.0;
  ClockMode clock = ClockMode::kLockstep;
};

// Fixed-size record of one tick: telemetry (RT -> logger) and per-tick observers.
struct TickRecord {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  JointState state;
  JointReference reference;
  JointCommand command;
  double compute_us = 0.0;  // CPU time of read+update+write on the loop thread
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

class ControlLoop {
 public:
  ControlLoop(HardwareInterface& hardware, const LoopConfig& config);

  // Off-RT, between runs. Null reference holds the present position.
  void set_reference(ReferenceSource* reference) noexcept { reference_ = reference; }
  void set_observer(TickObserver* observer) noexcept { observer_ = observer; }
  void set_telemetry(TelemetryRing* ring) noexcept { telemetry_ = ring; }
  // Off-RT, between runs: the controller is activated on the next tick from the
  // present state and the last command (bumpless). Fails if the HAL lacks its interface.
  Status set_controller(Controller* controller) noexcept;

  // Runs `ticks` ticks on the calling thread (stops early on request_stop or a HAL error).
  Status run_ticks(std::uint64_t ticks) noexcept;
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }

  std::uint64_t ticks_done() const noexcept { return tick_; }
  std::uint64_t overruns() const noexcept { return overruns_; }
  std::uint64_t telemetry_dropped() const noexcept { return dropped_; }
  const TickStats& stats() const noexcept { return stats_; }
  void reset_stats() noexcept { stats_.reset(); }
  const JointCommand& last_command() const noexcept { return command_; }

 private:
  Status tick_once() noexcept;

  HardwareInterface& hardware_;
  LoopConfig config_;
  double period_s_;
  Controller* controller_ = nullptr;
  bool needs_activate_ = false;
  ReferenceSource* reference_ = nullptr;
  TickObserver* observer_ = nullptr;
  TelemetryRing* telemetry_ = nullptr;
  std::atomic<bool> stop_{false};
  std::uint64_t tick_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t dropped_ = 0;
  TickStats stats_;
  TickRecord record_;
  JointCommand command_;
  bool have_state_ = false;
  JointVector hold_position_rad_{};
  std::int64_t next_deadline_ns_ = 0;
};

}  // namespace purkinje
