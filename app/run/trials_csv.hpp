// trials.csv: one row per completed trial, each written whole by one write() as soon as the
// trial ends, so a crash (even SIGKILL) loses nothing written and leaves at most a row
// without its newline, which a resume cuts. `controller` is the one in charge at the trial's
// end (summary.json's events say when a switch or a fault changed it during the trial).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trial/trial_metrics.hpp"

namespace purkinje::app {

inline constexpr const char* kTrialsCsvHeader =
    "trial,task,controller,mae_rad,mae_aligned_rad,mae_s0_rad,mae_s1_rad,mae_e0_rad,mae_e1_rad,mae_w0_rad,"
    "mae_w1_rad,max_abs_err_rad,torque_rms_nm,overruns,tick_p99_us,faults";

// A row read back (on resume: the trials before the checkpoint).
struct TrialsCsvRow {
  std::uint64_t trial = 0;
  std::string controller;
  TrialResult result;
  std::uint64_t overruns = 0;
  std::string faults;  // "kind>to" of each fault in the trial, ';'-separated (summary.json has the rest)
};

class TrialsCsv {
 public:
  // Creates the file with its header. Throws ResourceError naming the file.
  TrialsCsv(std::string path, std::string task);
  // Resume: keeps the rows of trials 0 .. keep_trials-1, drops the rest and any torn last
  // row, and appends after them. Throws CheckpointError naming the file and line when
  // the header differs or a kept trial is missing or malformed.
  TrialsCsv(std::string path, std::string task, std::uint64_t keep_trials);
  ~TrialsCsv();
  TrialsCsv(const TrialsCsv&) = delete;
  TrialsCsv& operator=(const TrialsCsv&) = delete;

  // `faults`: the trial's fallbacks and holds with their cause ("non_finite>loop-hold;...").
  void append(std::uint64_t trial, const std::string& controller, const TrialResult& r, std::uint64_t overruns,
              const std::string& faults = "");
  const std::string& path() const { return path_; }
  const std::vector<TrialsCsvRow>& kept_rows() const { return kept_; }

 private:
  void write_whole(const std::string& text);

  std::string path_;
  std::string task_;
  int fd_ = -1;
  std::vector<TrialsCsvRow> kept_;
};

}  // namespace purkinje::app
