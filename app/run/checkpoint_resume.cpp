#include "run/checkpoint_resume.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

constexpr const char* kRestoreCheckName = "restored-check.bin";

std::string telemetry_text(const RunOptions& o) {
  if (!o.telemetry_trials.empty()) {
    std::string list;
    for (std::uint64_t t : o.telemetry_trials) {
      if (!list.empty()) list += ',';
      list += std::to_string(t);
    }
    return list;
  }
  return to_string(o.telemetry);
}

std::vector<RunInputFile> input_files_of(const TaskConfig& task) {
  std::vector<RunInputFile> files;
  const std::pair<const char*, std::string> named[] = {
      {"arm", task.arm_file},           {"urdf", task.arm.urdf_path},
      {"dynamics", task.arm.dynamics ? task.arm.dynamics->source : ""},
      {"position", task.position_path}, {"velocity", task.velocity_path}};
  for (const auto& [role, path] : named)
    if (!path.empty()) files.push_back({role, fs::absolute(path).string(), file_fnv1a64(path)});
  return files;
}

}  // namespace

void check_inputs_unchanged(const ResumePoint& point, const TaskConfig& task, const std::string& run_dir) {
  const std::vector<RunInputFile> now = input_files_of(task);
  for (const RunInputFile& was : point.record.inputs) {
    const auto same_role = [&](const RunInputFile& f) { return f.role == was.role; };
    const auto it = std::find_if(now.begin(), now.end(), same_role);
    if (it == now.end() || it->path != was.path)
      throw CheckpointError("the task now names " + (it == now.end() ? std::string("no ") + was.role + " file"
                                                                       : it->path) +
                            " as its " + was.role + " file, the run in " + run_dir + " started with " + was.path +
                            ": restore it, or start a new run");
    if (it->fnv != was.fnv)
      throw CheckpointError(was.path + ": the " + was.role + " file changed since the run in " + run_dir +
                            " started (fnv1a64 " + hex64(it->fnv) + ", the run's " + hex64(was.fnv) +
                            "): restore it, or start a new run");
  }
  if (point.record.inputs.empty())
    std::fprintf(stderr, "purkinje: warning: --resume: %s/%s predates the arm and trajectory check: only the task "
                 "file is known unchanged\n", run_dir.c_str(), kRunRecordName);
}

RunRecord run_record_of(const RunOptions& options, const TaskConfig& task, const std::string& controller,
                        std::uint64_t trials, std::uint64_t seed) {
  RunRecord r;
  r.inputs = input_files_of(task);
  r.task_path = fs::absolute(options.task_path).string();
  r.task_fnv = file_fnv1a64(options.task_path);
  r.controller = controller;
  r.trials = trials;
  r.seed = seed;
  r.telemetry = telemetry_text(options);
  r.hal = options.hal;
  r.dds_file = options.dds_file.empty() ? "" : fs::absolute(options.dds_file).string();
  r.realtime = options.realtime;
  return r;
}

ResumePoint read_resume_point(const std::string& run_dir) {
  ResumePoint p;
  p.record = read_run_record(run_dir);
  p.progress = read_checkpoint_progress(run_dir);
  const std::string progress_path = checkpoint_path(run_dir, kCheckpointProgressName);
  std::uint64_t task_fnv = 0;
  try {
    task_fnv = file_fnv1a64(p.record.task_path);
  } catch (const std::runtime_error& e) {
    throw CheckpointError(std::string(e.what()) + " (the task of the run in " + run_dir + ")");
  }
  if (task_fnv != p.record.task_fnv)
    throw CheckpointError(p.record.task_path + ": the task changed since the run in " + run_dir + " started (fnv1a64 " +
                          hex64(task_fnv) + ", the run's " + hex64(p.record.task_fnv) +
                          "): restore it, or start a new run");
  if (p.progress.task_fnv != p.record.task_fnv)
    throw CheckpointError(progress_path + ": task_fnv1a64 " + hex64(p.progress.task_fnv) + ", expected the run's " +
                          hex64(p.record.task_fnv) + " (" + kRunRecordName +
                          "): a checkpoint of another run's task; start a new run");
  if (p.progress.seed != p.record.seed)
    throw CheckpointError(progress_path + ": seed " + std::to_string(p.progress.seed) + ", expected the run's " +
                          std::to_string(p.record.seed));
  if (p.progress.trials_done >= p.record.trials)
    throw CheckpointError(progress_path + ": the run had done all its " + std::to_string(p.record.trials) +
                          " trials at its last checkpoint: nothing to resume");
  return p;
}

RunOptions resumed_options(const ResumePoint& point, const RunOptions& requested) {
  const RunRecord& r = point.record;
  RunOptions o;
  o.task_path = r.task_path;
  o.controller = r.controller;
  o.trials = r.trials;
  o.seed = r.seed;
  o.out_dir = requested.resume_dir;
  o.resume_dir = requested.resume_dir;
  o.telemetry = r.telemetry == "all" ? TelemetryMode::kAll : r.telemetry == "none" ? TelemetryMode::kNone
                                                                                     : TelemetryMode::kFirstLast;
  if (const auto list = parse_trial_list(r.telemetry)) o.telemetry_trials = *list;
  o.realtime = r.realtime;
  o.hal = r.hal;
  o.dds_file = r.dds_file;
  o.hooks = requested.hooks;
  return o;
}

std::uint64_t restore_controller_state(const std::string& run_dir, const CheckpointProgress& progress,
                                       Controller& controller) {
  const std::string progress_path = checkpoint_path(run_dir, kCheckpointProgressName);
  if (progress.controller != controller.name())
    throw CheckpointError(progress_path + ": controller: the checkpoint holds " + progress.controller +
                          "'s state, expected " + controller.name() + "'s (the run's controller)");
  if (progress.state_file.empty()) return 0;
  const std::string path = checkpoint_path(run_dir, progress.state_file);
  std::uint64_t fnv = 0;
  try {
    fnv = file_fnv1a64(path);
  } catch (const std::runtime_error& e) {
    throw CheckpointError(std::string(e.what()) + " (the state " + progress_path + " names)");
  }
  if (fnv != progress.state_fnv)
    throw CheckpointError(path + ": checksum mismatch: fnv1a64 " + hex64(fnv) + ", " + progress_path + " says " +
                          hex64(progress.state_fnv) + " (file corrupt or from another checkpoint)");
  try {
    if (!controller.load_state(path))
      throw CheckpointError(path + ": the " + std::string(controller.name()) + " controller cannot restore a state");
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError(e.what());
  }
  // What the controller now holds, saved again, must be the checkpoint's bytes.
  const std::string check = checkpoint_path(run_dir, kRestoreCheckName);
  std::uint64_t restored = 0;
  if (controller.save_state(check)) restored = file_fnv1a64(check);
  std::error_code ec;
  fs::remove(check, ec);
  if (restored != fnv)
    throw CheckpointError(path + ": the " + std::string(controller.name()) + " controller restored a state that "
                          "differs from the checkpoint (fnv1a64 " + hex64(restored) + ", expected " + hex64(fnv) + ")");
  return restored;
}

void write_checkpoint(const std::string& run_dir, const Controller& controller, CheckpointProgress progress) {
  fs::create_directories(fs::path(run_dir) / kCheckpointFolder);
  const std::string name = checkpoint_state_name(progress.trials_done);
  const std::string path = checkpoint_path(run_dir, name);
  progress.controller = controller.name();
  progress.state_file.clear();
  progress.state_fnv = 0;
  if (controller.save_state(path)) {
    sync_file_and_folder(path);
    progress.state_file = name;
    progress.state_fnv = file_fnv1a64(path);
  }
  // The progress record goes last: until its rename, the previous checkpoint stands whole.
  write_checkpoint_progress(run_dir, progress);
  remove_stale_checkpoint_states(run_dir, progress.state_file);
}

void checkpoint_after_trial(const std::string& run_dir, const Controller& controller, const CheckpointProgress& progress,
                            RunTotals& totals) {
  try {
    write_checkpoint(run_dir, controller, progress);
    ++totals.checkpoints_written;
  } catch (const std::exception& e) {
    const std::uint64_t trial = progress.trials_done - 1;
    totals.faults.push_back({trial, progress.ticks_done, "checkpoint_failed", "", "", e.what()});
    std::fprintf(stderr, "purkinje: warning: checkpoint after trial %llu failed (the last one stands): %s\n",
                 static_cast<unsigned long long>(progress.trials_done), e.what());
  }
}

void shift_to_whole_run(RunTotals& totals, std::uint64_t first_trial, std::int64_t tick_offset) {
  const auto shift = [&](RunFault& f) {
    if (f.kind == "checkpoint_failed") return;  // recorded in whole-run numbers already
    f.tick = static_cast<std::uint64_t>(static_cast<std::int64_t>(f.tick) + tick_offset);
    if (f.kind != "stopped" && f.kind != "switch_skipped") f.trial += first_trial;
  };
  for (RunFault& f : totals.events) shift(f);
  for (RunFault& f : totals.faults) shift(f);
}

std::uint64_t merge_resumed_telemetry(const std::string& run_dir, std::uint64_t checkpoint_ticks,
                                      std::int64_t tick_offset, double period_s) {
  const std::string main_path = (fs::path(run_dir) / "telemetry.csv").string();
  const std::string resumed_path = (fs::path(run_dir) / kResumedTelemetryName).string();
  std::ifstream resumed(resumed_path);
  if (!resumed) return 0;
  std::string kept, header;
  {
    std::ifstream in(main_path);
    std::stringstream s;
    s << in.rdbuf();
    const std::string text = s.str();
    std::istringstream lines(text.substr(0, text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1));
    for (std::string line; std::getline(lines, line);) {
      if (header.empty()) {
        header = line;
        kept += line + "\n";
        continue;
      }
      if (std::stoull(line.substr(0, line.find(','))) < checkpoint_ticks) kept += line + "\n";
    }
  }
  std::string line;
  std::getline(resumed, line);
  if (header.empty()) kept = line + "\n";  // the run logged nothing before the checkpoint
  std::uint64_t rows = 0;
  for (; std::getline(resumed, line); ++rows) {
    const std::size_t c1 = line.find(',');
    const std::size_t c2 = line.find(',', c1 + 1);
    if (c1 == std::string::npos || c2 == std::string::npos) break;  // a torn last row
    const auto tick = static_cast<std::int64_t>(std::stoull(line.substr(0, c1))) + tick_offset;
    const double time_s = std::stod(line.substr(c1 + 1, c2 - c1 - 1)) + static_cast<double>(tick_offset) * period_s;
    char shifted[64];
    std::snprintf(shifted, sizeof shifted, "%lld,%.9g", static_cast<long long>(tick), time_s);
    kept += shifted + line.substr(c2) + "\n";
  }
  write_file_atomically(main_path, kept);
  std::error_code ec;
  fs::remove(resumed_path, ec);
  return rows;
}

}  // namespace purkinje::app
