// Live-plot topics over DDS (std_msgs/Float64MultiArray: the tracking error per joint, the
// command per joint) at a rate the RT loop does not feel: on the RT thread only a copy into a
// lock-free ring every few ticks; a thread of its own publishes, off the RT path.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

#include "purkinje/hal/dds_hardware.hpp"
#include "purkinje/lockfree/spsc_ring.hpp"
#include "purkinje/loop/control_loop.hpp"

namespace purkinje::app {

class LiveTopics final : public TickObserver {
 public:
  // Forwards every tick to `inner` (the run's own observer, may be null) and publishes one
  // tick in round(loop_rate_hz / live_rate_hz).
  LiveTopics(hal::DdsHardware& dds, TickObserver* inner, double loop_rate_hz, double live_rate_hz);
  ~LiveTopics() override;
  LiveTopics(const LiveTopics&) = delete;
  LiveTopics& operator=(const LiveTopics&) = delete;

  // RT.
  void on_tick(const TickRecord& record) noexcept override;
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  struct Sample {
    JointVector error_rad{};
    JointCommand command;
  };
  void run();

  hal::DdsHardware& dds_;
  TickObserver* inner_;
  std::uint64_t every_;
  std::uint64_t ticks_ = 0;
  SpscRing<Sample, 64> ring_;
  std::atomic<bool> running_{true};
  std::atomic<std::uint64_t> dropped_{0};
  std::thread thread_;
};

}  // namespace purkinje::app
