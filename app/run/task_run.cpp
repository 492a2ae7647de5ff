#include "run/task_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>

#include "config/exit_code.hpp"
#include "config/path_util.hpp"
#include "purkinje/types/error.hpp"
#include "run/checkpoint.hpp"
#include "run/interrupt.hpp"
#include "run/memory_watchdog.hpp"
#include "run/run_folder.hpp"
#include "run/run_safety.hpp"
#include "run/run_task.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

LoopConfig loop_config_of(const RunInput& in, const RunHardware& hw) {
  LoopConfig c;
  c.rate_hz = 1.0 / in.task.sample_period_s;
  c.clock = in.options.realtime || hw.over_dds() ? ClockMode::kWallClock : ClockMode::kLockstep;
  c.overrun_fault_ticks = in.task.overrun_fault_ticks;
  return c;
}

std::size_t aligned_delay_samples(const TaskConfig& task) {
  return static_cast<std::size_t>(std::lround(task.aligned_delay_s / task.sample_period_s));
}

// Columns of the telemetry: Baxter's short names (left_s0: s0) on Baxter's arm, else the URDF's.
std::vector<std::string> joint_short_names(const std::vector<std::string>& joints) {
  bool baxter = joints.size() <= kJointShortNames.size();
  for (std::size_t j = 0; baxter && j < joints.size(); ++j) {
    const std::string& s = kJointShortNames[j];
    baxter = joints[j].size() >= s.size() && joints[j].compare(joints[j].size() - s.size(), s.size(), s) == 0;
  }
  if (!baxter) return joints;
  return {kJointShortNames.begin(), kJointShortNames.begin() + static_cast<std::ptrdiff_t>(joints.size())};
}

}  // namespace

TaskRun::TaskRun(RunInput input, RunHardware& hardware)
    : in_(std::move(input)),
      hw_(hardware),
      reference_(in_.trajectory, in_.segments),
      base_config_(base_controller_config(*hw_.hardware, in_.task, in_.trajectory)),
      factory_(in_.task, base_config_),
      loop_config_(loop_config_of(in_, hw_)),
      loop_(*hw_.hardware, loop_config_),
      manager_(loop_),
      metrics_(std::min(kMaeJoints, in_.trajectory.dof), aligned_delay_samples(in_.task), in_.task.samples_per_trial),
      observer_(metrics_, hw_.arm.get()),
      events_(loop_.ticks_done(), in_.task.samples_per_trial),
      short_names_(joint_short_names(in_.task.arm.joints)) {
  loop_.set_torque_hold(hw_.torque_hold.get());
  register_controllers();
  manager_.set_loader([this](const std::string& path) { return factory_.make(path); });
  if (in_.resume) {
    hold_folder();  // before restore_state writes its check file into the checkpoint folder
    restore_state();
  }
}

TaskRun::~TaskRun() = default;

// The controllers a task names, loaded, configured and registered before the loop starts, so
// a switch only hands over.
void TaskRun::register_controllers() {
  const TaskConfig& task = in_.task;
  const bool hold_fallback = use_hold_fallback(task, loop_);
  if (hold_fallback) totals_.fallback = kLoopHoldName;
  try {
    register_controller(in_.controller_name, "");
    if (!task.fallback.empty()) {
      try {
        register_controller(task.fallback, task.fallback_origin + ": fallback");
      } catch (const ConfigError& e) {
        if (task.fallback_given) throw;
        std::fprintf(stderr, "purkinje: warning: no fallback controller (a fault stops the run): %s\n", e.what());
      }
    }
    for (std::size_t i = 0; i < task.switches.size(); ++i)
      register_controller(task.switches[i].controller,
                          task.switches[i].origin + ": switches[" + std::to_string(i) + "].controller");
    factory_.check_parameter_blocks(registered_);
    primary_ = manager_.find(registered_.at(in_.controller_name));
    const Status attached = loop_.set_controller(primary_);
    if (!attached) throw ConfigError(in_.controller_name + ": " + attached.message);
    if (!hold_fallback) set_fallback();
    loop_.set_command_guard(command_bounds(task));
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(e.what());  // the task asks what the plugins cannot do
  }
}

void TaskRun::register_controller(const std::string& spec, const std::string& where) {
  if (registered_.count(spec) != 0) return;
  LoadedController plugin = [&] {
    try {
      return factory_.make(spec);
    } catch (const ConfigError& e) {
      throw ConfigError(where.empty() ? std::string(e.what()) : where + ": " + e.what());
    }
  }();
  if (spec == in_.controller_name) primary_info_ = plugin.info();
  // The same plugin under two spellings (a name and its path) is one controller.
  const std::string name = plugin.info().name;
  registered_[spec] = manager_.find(name) != nullptr ? name : manager_.add(std::move(plugin));
}

void TaskRun::set_fallback() {
  const TaskConfig& task = in_.task;
  const auto fallback = registered_.find(task.fallback);
  if (fallback == registered_.end()) return;
  try {
    manager_.set_fallback(fallback->second);
    totals_.fallback = fallback->second;
  } catch (const SwitchError& e) {
    // The default hold is a torque controller: a position-only robot runs without it.
    if (task.fallback_given) throw ConfigError(task.fallback_origin + ": fallback: " + e.what());
    std::fprintf(stderr, "purkinje: warning: no fallback controller (a fault stops the run): %s\n", e.what());
  }
}

void TaskRun::restore_state() {
  try {
    const std::uint64_t restored = restore_controller_state(in_.options.resume_dir, in_.resume->progress, *primary_);
    if (!in_.resume->progress.state_file.empty()) totals_.restored_state_fnv = hex64(restored);
  } catch (CheckpointError& e) {
    e.add_context("--resume");
    throw;
  }
}

// The --out folder, locked before anything in it is touched, for as long as the run lives.
void TaskRun::hold_folder() {
  const RunOptions& o = in_.options;
  // The plugin's own name, not --controller's PATH.so: a path in a folder name leaves runs/.
  const std::string controller = is_safe_name(primary_info_.name) ? primary_info_.name : "controller";
  out_dir_ = o.out_dir.empty() ? "runs/" + in_.task.name + "-" + controller + "-" + timestamp() : o.out_dir;
  const FolderUse use = in_.resume ? FolderUse::kResume : o.replace ? FolderUse::kReplace : FolderUse::kFresh;
  folder_ = std::make_unique<RunFolder>(out_dir_, use);
}

void TaskRun::open_outputs() {
  const RunOptions& o = in_.options;
  const TaskConfig& task = in_.task;
  if (!folder_) hold_folder();
  task_fnv_ = in_.resume ? in_.resume->record.task_fnv : 0;
  if (!in_.resume) {
    const RunRecord record = run_record_of(o, task, in_.controller_name, task.trials, task.seed);
    write_run_record(out_dir_, record);
    task_fnv_ = record.task_fnv;
  }
  loop_.set_reference(&reference_);
  init_totals();
  const std::string trials_path = (fs::path(out_dir_) / "trials.csv").string();
  trials_csv_ = in_.resume ? std::make_unique<TrialsCsv>(trials_path, task.name, in_.first_trial)
                           : std::make_unique<TrialsCsv>(trials_path, task.name);
  for (const TrialsCsvRow& row : trials_csv_->kept_rows()) {
    totals_.results.push_back(row.result);
    totals_.segments.push_back(reference_.segment_of(row.trial));
  }
  totals_.trials_completed = in_.first_trial;
  open_telemetry();
}

void TaskRun::init_totals() {
  const TaskConfig& task = in_.task;
  totals_.trials_requested = task.trials;
  totals_.telemetry_mode = to_string(in_.options.telemetry);
  totals_.clock = loop_config_.clock == ClockMode::kWallClock ? "wall_clock" : "lockstep";
  totals_.hal = hw_.kind;
  totals_.results.reserve(task.trials);
  totals_.max_torque_rate_nm_s = task.max_torque_rate_nm_s;
  totals_.max_torque_step_nm = loop_.command_guard().max_torque_step_nm();
  totals_.overrun_fault_ticks = task.overrun_fault_ticks;
  totals_.checkpoint_every_trials = task.checkpoint_every_trials;
  totals_.resumes = in_.resume ? in_.resume->progress.resumes + 1 : 0;
  totals_.resumed_at_trial = in_.first_trial;
}

void TaskRun::open_telemetry() {
  ring_ = std::make_unique<TelemetryRing>();
  if (in_.options.telemetry == TelemetryMode::kNone) return;
  // A resumed run's rows join telemetry.csv at its end, shifted to the whole run's ticks.
  const char* name = in_.resume ? kResumedTelemetryName : "telemetry.csv";
  logger_ = std::make_unique<TelemetryLogger>(*ring_, (fs::path(out_dir_) / name).string(), short_names_);
  logger_->start();
}

int TaskRun::exit_code() const {
  if (!totals_.error.empty()) return kExitFailure;
  // A `ctl stop` is the user's wish, not an interruption: the run ends as it should.
  return totals_.interrupted && !totals_.stopped_by_request ? kExitInterrupted : kExitOk;
}

}  // namespace purkinje::app
