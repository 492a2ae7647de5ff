// `purkinje run TASK.yaml`: composes the arm, the controller plugin and the loop, runs the
// task's trials and writes trials.csv, summary.json, telemetry.csv, the learned state and
// the plots into the output folder. The arm is simulated in-process or reached over DDS.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace purkinje::app {

enum class TelemetryMode { kFirstLast, kAll, kNone };

struct RunOptions {
  std::string task_path;
  std::string controller;              // empty: the task's default
  std::optional<std::uint64_t> trials; // the task's count when absent
  std::optional<std::uint64_t> seed;
  std::string out_dir;                 // empty: runs/<task>-<controller>-<timestamp>
  TelemetryMode telemetry = TelemetryMode::kFirstLast;
  bool realtime = false;               // wall-clock 500 Hz with SCHED_FIFO, instead of lockstep
  // sim: the Simbody arm in this process. dds: a robot (or `purkinje sim-robot`) over DDS,
  // configured by dds_file, in wall clock.
  std::string hal = "sim";
  std::string dds_file;
};

// Exit code: 0 done, 1 runtime failure, 2 configuration error, 130 interrupted (Ctrl-C).
// Errors go to stderr as one line.
int run_task(const RunOptions& options);

}  // namespace purkinje::app
