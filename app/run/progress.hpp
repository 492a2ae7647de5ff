// Run progress on stderr: a redrawn bar on a terminal, a plain line every ~5 % otherwise.
#pragma once

#include <chrono>
#include <cstdint>

namespace purkinje::app {

class Progress {
 public:
  explicit Progress(std::uint64_t total);
  // After trial `done` (1-based count) with that trial's MAE.
  void update(std::uint64_t done, double mae_rad);
  void finish();

 private:
  std::uint64_t total_;
  bool tty_;
  std::uint64_t last_step_ = 0;
  std::chrono::steady_clock::time_point start_;
  bool drawn_ = false;
};

}  // namespace purkinje::app
