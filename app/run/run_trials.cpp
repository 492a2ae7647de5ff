// TaskRun::run_trials: the start approach over DDS, then the trials one by one.
#include <sys/un.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "purkinje/services/control_channel.hpp"
#include "purkinje/types/error.hpp"
#include "run/checkpoint_resume.hpp"
#include "run/interrupt.hpp"
#include "run/memory_watchdog.hpp"
#include "run/progress.hpp"
#include "run/run_safety.hpp"
#include "run/task_run.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

std::string format_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

// The control socket, or none (with a warning) when the path cannot be a socket address.
std::unique_ptr<ControlChannel> open_control_channel(ControllerManager& manager, ControlLoop& loop,
                                                     const std::string& out_dir) {
  const std::string path = (fs::path(out_dir) / kControlSocketName).string();
  constexpr std::size_t kMaxSocketPath = sizeof(sockaddr_un::sun_path) - 1;
  if (path.size() > kMaxSocketPath) {
    std::fprintf(stderr, "purkinje: warning: %s: longer than a socket path may be (%zu characters): no "
                 "`purkinje ctl` for this run (use a shorter --out folder)\n", path.c_str(), kMaxSocketPath);
    return nullptr;
  }
  return std::make_unique<ControlChannel>(manager, path, &loop);  // a live socket of another run: error
}

// A scheduled switch, requested before the trial's first tick. A `ctl switch` still pending
// then (it came between trials) goes first: the scheduled one is recorded as skipped.
void schedule_switch(ControllerManager& manager, const ScheduledSwitch& s, const std::string& name,
                     std::uint64_t tick, RunTotals& totals) {
  try {
    manager.switch_to(name);
  } catch (const std::exception& e) {
    totals.faults.push_back({s.trial, tick, "switch_skipped", "", name, e.what()});
    std::fprintf(stderr, "purkinje: warning: %s: scheduled switch to %s skipped: %s\n", s.origin.c_str(),
                 name.c_str(), e.what());
  }
}

}  // namespace

void TaskRun::run_trials() {
  apply_realtime();
  interrupt_ = std::make_unique<InterruptGuard>(loop_);
  std::unique_ptr<ControlChannel> channel = open_control_channel(manager_, loop_, out_dir_);
  if (hw_.over_dds()) approach_start_pose();
  if (hw_.over_dds() && !hw_.dds_file.dds.live_topic_prefix.empty())
    live_ = std::make_unique<LiveTopics>(*hw_.dds, &observer_, 1.0 / in_.task.sample_period_s, hw_.dds_file.live_rate_hz);
  loop_.set_observer(live_ ? static_cast<TickObserver*>(live_.get()) : &observer_);
  overruns_at_start_ = loop_.overruns();
  ticks_at_start_ = loop_.ticks_done();
  events_.set_first_tick(ticks_at_start_);
  // The loop counts this process's ticks; the whole run's are the checkpoint's plus those.
  tick_offset_ = in_.resume ? static_cast<std::int64_t>(in_.resume->progress.ticks_done) -
                                  static_cast<std::int64_t>(ticks_at_start_)
                            : 0;
  Progress progress(in_.task.trials);
  TrialPerturbations previous;
  const auto wall_start = std::chrono::steady_clock::now();
  watchdog_ = std::make_unique<MemoryWatchdog>(loop_);
  for (std::uint64_t trial = in_.first_trial;
       trial < in_.task.trials && totals_.error.empty() && !totals_.interrupted; ++trial)
    if (!run_trial(trial, previous, progress)) break;
  watchdog_.reset();
  totals_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  progress.finish();
  channel.reset();  // no request reaches the manager from here on
  loop_.set_observer(&observer_);
  live_.reset();
}

void TaskRun::apply_realtime() {
  RtOptions options;
  options.enabled = in_.options.realtime;
  rt_ = apply_rt_options(options);
  for (const std::string& w : rt_.warnings) std::fprintf(stderr, "purkinje: warning: %s\n", w.c_str());
  if (in_.options.realtime) std::fprintf(stderr, "purkinje: %s", format_rt_report(options, rt_).c_str());
}

// The loop stops on a HAL read error, so it starts only once state flows; then the arm moves
// to the trajectory's start under a position ramp (a robot without position mode starts where it is).
void TaskRun::approach_start_pose() {
  if (!wait_for_dds_state()) return;
  if (!hw_.hardware->supports(CommandMode::kPosition)) {
    std::fprintf(stderr, "purkinje: warning: the robot offers no position mode: trials start where the arm is\n");
    return;
  }
  move_to_start();
}

bool TaskRun::wait_for_dds_state() {
  const DdsFile& file = hw_.dds_file;
  const auto waited_since = std::chrono::steady_clock::now();
  bool have_state = false;
  while (!(have_state = hw_.dds->wait_for_state(0.05)) && !interrupted() &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - waited_since).count() < file.wait_for_state_s) {
  }
  if (interrupted()) {
    totals_.interrupted = true;
    return false;
  }
  if (have_state) return true;
  const std::string what = "no joint state on " + file.dds.state_topic + " (domain " + std::to_string(file.dds.domain_id) +
                           ") within " + format_seconds(file.wait_for_state_s) +
                           ": is the robot (or purkinje sim-robot) running on the same domain and network?";
  totals_.faults.push_back({0, 0, "stopped", "", "", what});
  totals_.error = what;
  return false;
}

void TaskRun::move_to_start() {
  std::uint64_t ticks = 0;
  const Status moved = approach_pose(loop_, *hw_.hardware, base_config_, in_.start().position_rad,
                                     hw_.dds_file.approach, in_.task.sample_period_s, ticks);
  if (!moved) {
    totals_.faults.push_back({0, loop_.ticks_done(), "stopped", "", "", moved.message});
    totals_.error = std::string("start approach: ") + moved.message;
  } else if (interrupted()) {
    totals_.interrupted = true;
  }
  events_.collect(manager_, totals_);
  loop_.set_controller(primary_);
  loop_.reset_stats();
}

// One trial; false when the run ends with it (a fault, Ctrl-C, `ctl stop`, the hooks).
bool TaskRun::run_trial(std::uint64_t trial, TrialPerturbations& previous, Progress& progress) {
  if (manager_.stop_requested()) {
    totals_.interrupted = totals_.stopped_by_request = true;
    return false;
  }
  if (hw_.over_dds() && loop_.awaiting_resume() && !reapproach_if_held(trial)) return false;
  begin_trial(trial, previous);
  const std::uint64_t overruns_before = loop_.overruns();
  const std::uint64_t ticks_before = loop_.ticks_done();
  const Status status = loop_.run_ticks(in_.task.samples_per_trial);
  events_.collect(manager_, totals_);
  totals_.simulated_time_s = static_cast<double>(loop_.ticks_done() - ticks_at_start_) * in_.task.sample_period_s;
  if (!status) {
    totals_.faults.push_back({trial, loop_.ticks_done(), "stopped", "", "", status.message});
    totals_.error = "trial " + std::to_string(trial) + ": " + status.message;
    return false;
  }
  if (watchdog_->tripped()) {
    record_memory_fault(trial);
    return false;
  }
  // A `ctl stop` after the trial's last tick lets it count; the loop's top then stops.
  if (interrupted() || loop_.ticks_done() - ticks_before < in_.task.samples_per_trial) {
    totals_.interrupted = true;  // the unfinished trial is not scored
    totals_.stopped_by_request = !interrupted() && manager_.stop_requested();
    return false;
  }
  score_trial(trial, overruns_before, progress);
  if (in_.options.hooks != nullptr && !in_.options.hooks->after_trial(trial + 1, totals_)) {
    totals_.interrupted = totals_.stopped_by_request = true;
    return false;
  }
  return true;
}

// The watchdog e-stopped the loop: the run ends with the fault (the e-stop itself is recorded
// with the others at the wrap-up).
void TaskRun::record_memory_fault(std::uint64_t trial) {
  constexpr double kMiB = 1024.0 * 1024.0;
  char what[256];
  std::snprintf(what, sizeof what,
                "resident memory grew from %.0f MiB to %.0f MiB during the trials, past the %.0f MiB allowed: "
                "a controller allocates on the RT path; the loop holds the arm",
                static_cast<double>(watchdog_->baseline_bytes()) / kMiB,
                static_cast<double>(watchdog_->tripped_at_bytes()) / kMiB,
                static_cast<double>(watchdog_->limit_bytes()) / kMiB);
  totals_.faults.push_back({trial, loop_.ticks_done(), "memory", "", kLoopHoldName, what});
  totals_.error = "trial " + std::to_string(trial) + ": " + what;
}

// After a stale episode the loop holds the pose it found: back to the trial's start, then the
// controller that was in charge. False when the run ends there (a fault, Ctrl-C, `ctl stop`).
bool TaskRun::reapproach_if_held(std::uint64_t trial) {
  events_.collect(manager_, totals_);
  std::uint64_t approach_ticks = 0;
  const Status moved = reapproach(loop_, *hw_.hardware, base_config_,
                                  in_.trajectory.sample(in_.segments[trial], 0).position_rad, hw_.dds_file.approach,
                                  in_.task.sample_period_s, trial, totals_, approach_ticks);
  events_.skip_ticks(approach_ticks);
  if (!moved) {
    totals_.faults.push_back({trial, loop_.ticks_done(), "stopped", "", "", moved.message});
    totals_.error = std::string("re-approach: ") + moved.message;
    return false;
  }
  if (interrupted() || manager_.stop_requested()) {  // the approach took the stop request
    totals_.interrupted = true;
    totals_.stopped_by_request = !interrupted();
    return false;
  }
  return true;
}

// Off-RT, between trials: the arm's perturbations, the reference, the metrics, the telemetry
// and a scheduled switch for this trial.
void TaskRun::begin_trial(std::uint64_t trial, TrialPerturbations& previous) {
  const TaskConfig& task = in_.task;
  if (hw_.arm) {
    const TrialPerturbations now = task.perturbations_for(trial);
    hw_.arm->begin_trial(now, trial == in_.first_trial ? nullptr : &previous);
    previous = now;
  }
  reference_.begin_trial(trial, loop_.ticks_done());
  metrics_.begin_trial();
  loop_.set_telemetry(logs_telemetry(in_.options, trial, task.trials) ? ring_.get() : nullptr);
  if (const ScheduledSwitch* s = task.switch_at(trial))
    schedule_switch(manager_, *s, registered_.at(s->controller), loop_.ticks_done(), totals_);
}

void TaskRun::score_trial(std::uint64_t trial, std::uint64_t overruns_before, Progress& progress) {
  const TrialResult result = metrics_.result();
  const std::string active = manager_.active_name();
  trials_csv_->append(trial, active.empty() ? kLoopHoldName : active, result, loop_.overruns() - overruns_before,
                      trial_faults(totals_, trial));
  totals_.results.push_back(result);
  totals_.segments.push_back(reference_.segment_of(trial));
  totals_.trials_completed = trial + 1;
  progress.update(trial + 1, result.mae_rad);
  // Between trials the loop is not ticking: the controller's state holds still to be saved.
  // The last trial's too: a finished run then has nothing left to resume.
  const std::uint64_t every = in_.task.checkpoint_every_trials;
  if (every != 0 && ((trial + 1) % every == 0 || trial + 1 == in_.task.trials)) checkpoint(trial + 1);
}

void TaskRun::checkpoint(std::uint64_t trials_done) {
  CheckpointProgress point;
  point.trials_done = trials_done;
  point.ticks_done = run_ticks_now();
  point.seed = in_.task.seed;
  point.task_fnv = task_fnv_;
  point.resumes = totals_.resumes;
  checkpoint_after_trial(out_dir_, *primary_, point, totals_);
}

std::uint64_t TaskRun::run_ticks_now() const {
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(loop_.ticks_done()) + tick_offset_);
}

}  // namespace purkinje::app
