// `purkinje run --resume DIR` and the checkpoints it resumes from: what run_task calls
// between trials (write_checkpoint) and around a resumed run (restore, telemetry merge).
#pragma once

#include <cstdint>
#include <string>

#include "config/task_config.hpp"
#include "purkinje/plugin_api/controller_interface.hpp"
#include "run/checkpoint.hpp"
#include "run/run_options.hpp"
#include "run/run_summary.hpp"

namespace purkinje::app {

// A resumed run: how it was started and where its last checkpoint left it.
struct ResumePoint {
  RunRecord record;
  CheckpointProgress progress;
};

// Reads DIR's run record and last checkpoint and checks the task file is unchanged;
// throws CheckpointError naming the file and what is wrong.
ResumePoint read_resume_point(const std::string& run_dir);
// After the task is loaded: the arm, URDF and trajectory files it names are those the run
// started with (by path and FNV-1a 64). Throws CheckpointError naming the changed file.
void check_inputs_unchanged(const ResumePoint& point, const TaskConfig& task, const std::string& run_dir);
// The options the run was started with, in `run_dir`, keeping `requested`'s hooks.
RunOptions resumed_options(const ResumePoint& point, const RunOptions& requested);
RunRecord run_record_of(const RunOptions& options, const TaskConfig& task, const std::string& controller,
                        std::uint64_t trials, std::uint64_t seed);

// Loads the checkpoint's state into `controller` after checking its checksum, then saves it
// again and compares: returns the state's FNV-1a 64, equal to the checkpoint's bit for bit.
// Throws CheckpointError (checksum mismatch, a state the controller refuses, a differing save).
std::uint64_t restore_controller_state(const std::string& run_dir, const CheckpointProgress& progress,
                                       Controller& controller);

// Saves the controller's state and `progress` (state_file and state_fnv filled in here) into
// DIR/checkpoint/, atomically, then removes the older state files. Throws ResourceError.
void write_checkpoint(const std::string& run_dir, const Controller& controller, CheckpointProgress progress);

// write_checkpoint between trials; a failure is recorded in `totals` (kind checkpoint_failed)
// and warned about, and the run goes on with the last checkpoint standing.
void checkpoint_after_trial(const std::string& run_dir, const Controller& controller, const CheckpointProgress& progress,
                            RunTotals& totals);

// A resumed run's loop counts ticks and trials from its own start: summary.json gives the
// whole run's, so its events and faults are shifted by the checkpoint's trials and ticks.
void shift_to_whole_run(RunTotals& totals, std::uint64_t first_trial, std::int64_t tick_offset);

// The telemetry file a resumed run writes while it runs, merged into telemetry.csv at its end.
inline constexpr const char* kResumedTelemetryName = "telemetry.resumed.csv";
// Keeps telemetry.csv's whole rows of ticks before `checkpoint_ticks`, then appends the resumed
// file's rows with their tick and time shifted by `tick_offset` ticks of `period_s`, and
// removes the resumed file. Returns the rows appended.
std::uint64_t merge_resumed_telemetry(const std::string& run_dir, std::uint64_t checkpoint_ticks,
                                      std::int64_t tick_offset, double period_s);

}  // namespace purkinje::app
