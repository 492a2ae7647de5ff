// What `purkinje run` is asked to do: the task, the controller, the trials, the outputs, the
// arm (in-process or over DDS), `--resume`, and the hooks a command built on it (soak) adds.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace purkinje::app {

struct TaskConfig;
struct RunTotals;

// What a command built on `run` (soak) adds to it; every call is off-RT, between trials.
class RunHooks {
 public:
  virtual ~RunHooks() = default;
  // After the task file is read, before anything is built from it.
  virtual void adjust_task(TaskConfig& /*task*/) {}
  // After each completed trial; false ends the run as a `ctl stop` does.
  virtual bool after_trial(std::uint64_t /*trials_done*/, const RunTotals& /*totals*/) { return true; }
  // Once, with the run's totals, after summary.json is written.
  virtual void finished(const RunTotals& /*totals*/) {}
};

enum class TelemetryMode { kFirstLast, kAll, kNone };

struct RunOptions {
  std::string task_path;
  std::string controller;              // empty: the task's default
  std::optional<std::uint64_t> trials; // the task's count when absent
  std::optional<std::uint64_t> seed;
  std::string out_dir;                 // empty: runs/<task>-<controller>-<timestamp>
  bool replace = false;                // delete an earlier run's outputs in out_dir (else refused)
  TelemetryMode telemetry = TelemetryMode::kFirstLast;
  std::vector<std::uint64_t> telemetry_trials;  // non-empty: exactly these trials (0-based)
  bool realtime = false;               // wall-clock 500 Hz with SCHED_FIFO, instead of lockstep
  // sim: the Simbody arm in this process. dds: a robot (or `purkinje sim-robot`) over DDS,
  // configured by dds_file, in wall clock.
  std::string hal = "sim";
  std::string dds_file;
  // `--resume DIR`: continue the run in DIR from its last checkpoint, started as DIR's
  // run-record.txt says (the other options are ignored).
  std::string resume_dir;
  RunHooks* hooks = nullptr;  // not owned
};

// "0,249,499" as trial numbers; nullopt unless it is a comma list of whole numbers.
inline std::optional<std::vector<std::uint64_t>> parse_trial_list(const std::string& text) {
  std::vector<std::uint64_t> trials;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    if (item.empty() || item.size() > 18 || item.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    trials.push_back(std::stoull(item));
    at = comma + 1;
  }
  return trials;
}

// Whether trial `trial` of `trials` goes to telemetry.csv.
inline bool logs_telemetry(const RunOptions& o, std::uint64_t trial, std::uint64_t trials) {
  if (o.telemetry == TelemetryMode::kNone) return false;
  if (!o.telemetry_trials.empty())
    return std::find(o.telemetry_trials.begin(), o.telemetry_trials.end(), trial) != o.telemetry_trials.end();
  return o.telemetry == TelemetryMode::kAll || trial == 0 || trial + 1 == trials;
}

// As the run record and summary.json spell it: first-last, all or none.
const char* to_string(TelemetryMode mode);

}  // namespace purkinje::app
