// trials.csv: one row per completed trial, flushed at once so a crash loses nothing written.
// `controller` is the one in charge at the trial's end (summary.json's events say when a
// switch or a fault changed it during the trial).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "trial_metrics.hpp"

namespace purkinje::app {

inline constexpr const char* kTrialsCsvHeader =
    "trial,task,controller,mae_rad,mae_aligned_rad,mae_s0_rad,mae_s1_rad,mae_e0_rad,mae_e1_rad,mae_w0_rad,"
    "mae_w1_rad,max_abs_err_rad,torque_rms_nm,overruns,tick_p99_us";

class TrialsCsv {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  TrialsCsv(std::string path, std::string task);
  ~TrialsCsv();
  TrialsCsv(const TrialsCsv&) = delete;
  TrialsCsv& operator=(const TrialsCsv&) = delete;

  void append(std::uint64_t trial, const std::string& controller, const TrialResult& r, std::uint64_t overruns);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string task_;
  std::FILE* file_ = nullptr;
};

}  // namespace purkinje::app
