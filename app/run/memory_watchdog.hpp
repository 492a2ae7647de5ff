// The run's resident memory, watched off the RT thread. Memory is sized at configure time and
// the RT path never allocates, so the process does not grow while the trials run; a plugin that
// allocates per tick (against the plugin contract) would grow it until the machine swaps or the
// OOM killer ends the run with nothing written. Past the bound the watchdog e-stops the loop (its
// hold, for good: the controller is deactivated at the next tick) and the run ends with the
// fault after the trial, which finishes under the hold.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "purkinje/loop/control_loop.hpp"

namespace purkinje::app {

// The growth allowed over the resident size at the start of the trials: the larger of 256 MiB
// and that size again. A checkpoint's transient copy of the paper's network's weights (36 M
// floats, 144 MB) fits under it; 800 kB leaked per tick passes it in well under a second.
inline constexpr std::uint64_t kMinMemoryGrowthBytes = 256ull << 20;
std::uint64_t memory_growth_limit_bytes(std::uint64_t baseline_bytes);

// This process's resident set (/proc/self/statm), bytes; 0 where it cannot be read.
std::uint64_t resident_bytes();

class MemoryWatchdog {
 public:
  // Starts the watching thread, polling every `period_s`; the baseline is the resident size now.
  MemoryWatchdog(ControlLoop& loop, double period_s = 0.05);
  ~MemoryWatchdog();
  MemoryWatchdog(const MemoryWatchdog&) = delete;
  MemoryWatchdog& operator=(const MemoryWatchdog&) = delete;

  bool tripped() const noexcept { return tripped_.load(std::memory_order_acquire); }
  std::uint64_t baseline_bytes() const noexcept { return baseline_bytes_; }
  std::uint64_t limit_bytes() const noexcept { return limit_bytes_; }
  // The resident size seen when it tripped (0 before).
  std::uint64_t tripped_at_bytes() const noexcept { return tripped_at_bytes_.load(std::memory_order_acquire); }

 private:
  void watch(double period_s);

  ControlLoop& loop_;
  std::uint64_t baseline_bytes_;
  std::uint64_t limit_bytes_;
  std::atomic<bool> tripped_{false};
  std::atomic<std::uint64_t> tripped_at_bytes_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace purkinje::app
