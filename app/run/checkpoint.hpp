// Nothing learned is lost: a run folder's record of how it was started (run-record.txt) and,
// every N trials, checkpoint/: the controller's learned state and progress.txt (trials done,
// loop ticks, seed, the state file and its checksum). Every file is written atomically
// (temporary file in the same folder, fsync, rename, fsync of the folder) and ends with a
// checksum line, so a crash leaves the last checkpoint whole or the one before it.
// Both records are `key value` lines, then `fnv1a64 <16 hex digits>` of every byte before it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "purkinje/types/error.hpp"

namespace purkinje::app {

inline constexpr const char* kRunRecordName = "run-record.txt";
inline constexpr const char* kCheckpointFolder = "checkpoint";
inline constexpr const char* kCheckpointProgressName = "progress.txt";
inline constexpr std::uint64_t kCheckpointFormatVersion = 1;

std::string hex64(std::uint64_t value);
// FNV-1a 64 of a whole file; throws ResourceError naming it when it cannot be read.
std::uint64_t file_fnv1a64(const std::string& path);

// Writes `bytes` to `path` atomically; throws ResourceError naming the path.
void write_file_atomically(const std::string& path, const std::string& bytes);
// fsyncs a file already written (e.g. by a plugin's save_state) and its folder.
void sync_file_and_folder(const std::string& path);

// A file the task names (the arm, its URDF and identified dynamics, the trajectories), by role: a run resumed on
// another arm or trajectory would splice two experiments into one trials.csv.
inline constexpr const char* kRunInputRoles[] = {"arm", "urdf", "dynamics", "position", "velocity"};
struct RunInputFile {
  std::string role;  // arm | urdf | position | velocity
  std::string path;  // absolute
  std::uint64_t fnv = 0;
};

// How a run was started: what --resume needs to start it again the same way.
struct RunRecord {
  std::string task_path;        // absolute
  std::uint64_t task_fnv = 0;   // of the task file's bytes: a changed task refuses to resume
  std::string controller;
  std::uint64_t trials = 0;
  std::uint64_t seed = 0;
  std::string telemetry;        // first-last | all | none
  std::string hal;              // sim | dds
  std::string dds_file;
  bool realtime = false;
  std::vector<RunInputFile> inputs;  // `input_<role> <fnv> <path>`; absent from older records
};

// Where a run stood at its last checkpoint.
struct CheckpointProgress {
  std::uint64_t trials_done = 0;
  std::uint64_t ticks_done = 0;  // loop ticks of those trials
  std::uint64_t seed = 0;
  std::uint64_t task_fnv = 0;
  std::string controller;        // whose state the state file holds
  std::string state_file;        // in the checkpoint folder; empty: the controller has none
  std::uint64_t state_fnv = 0;
  std::uint64_t resumes = 0;     // how often the run was resumed before this checkpoint
};

void write_run_record(const std::string& run_dir, const RunRecord& record);
// Throws CheckpointError naming the file, line and what is wrong.
RunRecord read_run_record(const std::string& run_dir);

void write_checkpoint_progress(const std::string& run_dir, const CheckpointProgress& progress);
// Throws CheckpointError: no checkpoint, truncated, bad checksum, wrong version, bad field.
CheckpointProgress read_checkpoint_progress(const std::string& run_dir);

// The state file of the checkpoint after `trials_done` trials, in the checkpoint folder.
std::string checkpoint_state_name(std::uint64_t trials_done);
std::string checkpoint_path(const std::string& run_dir, const std::string& name);
// Removes the state files of the checkpoint folder but `keep` (older checkpoints).
void remove_stale_checkpoint_states(const std::string& run_dir, const std::string& keep);

}  // namespace purkinje::app
