#include "run_command.hpp"

#include <cmath>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <sys/un.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "checkpoint_resume.hpp"
#include "config_error.hpp"
#include "controller_factory.hpp"
#include "dds_config_file.hpp"
#include "in_process_arm.hpp"
#include "metrics_observer.hpp"
#include "plots.hpp"
#include "progress.hpp"
#include "purkinje/services/control_channel.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/controller_manager.hpp"
#include "purkinje/hal/dds_hardware.hpp"
#include "purkinje/services/plugin_loader.hpp"
#include "purkinje/services/rt_setup.hpp"
#include "purkinje/services/telemetry_logger.hpp"
#include "live_topics.hpp"
#include "run_events.hpp"
#include "run_safety.hpp"
#include "dds_run_record.hpp"
#include "run_summary.hpp"
#include "start_approach.hpp"
#include "task_config.hpp"
#include "trajectory.hpp"
#include "trial_order.hpp"
#include "trial_reference.hpp"
#include "trials_csv.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

constexpr int kExitRuntime = 1;
constexpr int kExitConfig = 2;
constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report it
constexpr int kDdsThreadsBelowLoop = 10;  // SCHED_FIFO priority steps

// The signal handler's only way to the loop; request_stop is an atomic store.
std::atomic<ControlLoop*> g_loop{nullptr};
volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_interrupt(int) {
  g_interrupted = 1;
  if (ControlLoop* loop = g_loop.load()) loop->request_stop();
}

class InterruptGuard {
 public:
  explicit InterruptGuard(ControlLoop& loop) {
    g_interrupted = 0;
    g_loop.store(&loop);
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &previous_int_);
    sigaction(SIGTERM, &sa, &previous_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
    g_loop.store(nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

const char* to_string(TelemetryMode mode) {
  switch (mode) {
    case TelemetryMode::kAll: return "all";
    case TelemetryMode::kNone: return "none";
    case TelemetryMode::kFirstLast: break;
  }
  return "first-last";
}

std::string format_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "purkinje: %s\n", message.c_str());
  return code;
}

// The controllers a task names (its controller, fallback and scheduled switches), loaded,
// configured and registered before the loop starts, so a switch only hands over.
struct TaskControllers {
  std::map<std::string, std::string> registered;  // as the task names it -> registry name
  PluginInfo primary;
};

TaskControllers register_task_controllers(const TaskConfig& task, const std::string& primary,
                                          const ControllerFactory& factory, ControllerManager& manager) {
  TaskControllers out;
  const auto add = [&](const std::string& spec, const std::string& where) {
    if (out.registered.count(spec) != 0) return;
    LoadedController plugin = [&] {
      try {
        return factory.make(spec);
      } catch (const ConfigError& e) {
        throw ConfigError(where.empty() ? std::string(e.what()) : where + ": " + e.what());
      }
    }();
    if (spec == primary) out.primary = plugin.info();
    // The same plugin under two spellings (a name and its path) is one controller.
    const std::string name = plugin.info().name;
    out.registered[spec] = manager.find(name) != nullptr ? name : manager.add(std::move(plugin));
  };
  add(primary, "");
  if (!task.fallback.empty()) {
    try {
      add(task.fallback, task.fallback_origin + ": fallback");
    } catch (const ConfigError& e) {
      if (task.fallback_given) throw;
      std::fprintf(stderr, "purkinje: warning: no fallback controller (a fault stops the run): %s\n", e.what());
    }
  }
  for (std::size_t i = 0; i < task.switches.size(); ++i)
    add(task.switches[i].controller, task.switches[i].origin + ": switches[" + std::to_string(i) + "].controller");
  return out;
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

// The e-stop as summary.json records it: in the faults and the events, with its trial.
void record_estop(const ControlLoop& loop, std::uint64_t first_trial, std::uint64_t ticks_at_start,
                  std::int64_t tick_offset, std::size_t samples_per_trial, const std::string& from, RunTotals& totals) {
  if (!loop.estopped()) return;
  totals.estopped = true;
  totals.estop_tick = static_cast<std::uint64_t>(static_cast<std::int64_t>(loop.estop_tick()) + tick_offset);
  totals.estop_trial = first_trial + (loop.estop_tick() - std::min(loop.estop_tick(), ticks_at_start)) / samples_per_trial;
  std::string in_charge = from;  // the last switch or hand-over before it says who was
  for (const RunFault& e : totals.events)
    if (e.tick <= totals.estop_tick && !e.to.empty()) in_charge = e.to;
  const RunFault estop{totals.estop_trial, totals.estop_tick, "estop", in_charge, kLoopHoldName,
                       "emergency stop from the control channel: the loop held the arm from then on"};
  totals.faults.push_back(estop);
  totals.events.push_back(estop);
}

}  // namespace

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

int run_task(const RunOptions& requested) {
  // --- Configuration: every failure here is the user's input, exit 2.
  std::optional<ResumePoint> resume;
  RunOptions options = requested;
  if (!requested.resume_dir.empty()) {
    try {
      resume = read_resume_point(requested.resume_dir);
    } catch (const CheckpointError& e) {
      return fail(kExitConfig, std::string("--resume: ") + e.what());
    }
    options = resumed_options(*resume, requested);
  }
  TaskConfig task;
  Trajectory trajectory;
  try {
    task = load_task(options.task_path);
    if (options.hooks != nullptr) options.hooks->adjust_task(task);
    if (options.trials) task.trials = *options.trials;
    if (options.seed) task.seed = *options.seed;
    trajectory = make_trajectory(task.position_path, task.velocity_path, task.sample_period_s, task.samples_per_trial,
                                 task.segments);
    check_velocity_limits(trajectory, task);
  } catch (const ConfigError& e) {
    return fail(kExitConfig, e.what());
  }
  if (task.trials == 0) return fail(kExitConfig, "--trials: expected a positive number of trials, got 0");
  const std::string controller_name = options.controller.empty() ? task.controller : options.controller;
  const std::vector<std::uint32_t> segments = trial_segments(task.order, task.segments, task.trials, task.seed);
  TrialReference reference(trajectory, segments);
  const std::uint64_t first_trial = resume ? resume->progress.trials_done : 0;

  const JointReference& start = trajectory.sample(segments[first_trial], 0);
  task.arm.initial_position_rad.assign(start.position_rad.begin(), start.position_rad.begin() + trajectory.dof);

  const bool over_dds = options.hal == "dds";
  DdsFile dds_file;
  std::unique_ptr<InProcessArm> arm;           // the arm in this process (hal sim)
  std::unique_ptr<hal::DdsHardware> dds;       // or a robot over DDS
  ForwardKinematics fk;                        // the arm's kinematics for the plots
  std::string cyclonedds_uri;
  if (over_dds) {
    try {
      dds_file = load_dds_file(options.dds_file);
      fit_to_loop(dds_file, 1.0 / task.sample_period_s, task.arm.gravity_compensation_in_torque_mode);
    } catch (const ConfigError& e) {
      return fail(kExitConfig, e.what());
    }
    if (!task.perturbations.empty())
      return fail(kExitConfig, task.perturbations.front().origin +
                                   ": perturbations: expected none with --hal dds (they act on the simulated arm; "
                                   "run them with --hal sim)");
    if (dds_file.dds.joint_names.size() != trajectory.dof)
      return fail(kExitConfig, dds_file.file + ": joint_names: expected " + std::to_string(trajectory.dof) +
                                   " joints (the trajectory's columns), got " +
                                   std::to_string(dds_file.dds.joint_names.size()));
    try {
      fk = make_forward_kinematics(task.arm);
    } catch (const std::exception& e) {
      return fail(kExitConfig, task.arm_file + ": " + e.what());
    }
    cyclonedds_uri = apply_cyclonedds_uri(dds_file);
    // The backend's and Cyclone's threads inherit the creating thread's policy: with
    // --realtime they run SCHED_FIFO just below the loop, so a loaded machine delays
    // neither the state's arrival nor the command's departure.
    if (options.realtime) {
      RtOptions dds_threads;
      dds_threads.enabled = true;
      dds_threads.priority -= kDdsThreadsBelowLoop;
      apply_rt_options(dds_threads);
    }
    try {
      dds = std::make_unique<hal::DdsHardware>(dds_file.dds);
    } catch (const std::exception& e) {
      return fail(kExitRuntime, dds_file.file + ": " + e.what());
    }
  } else {
    try {
      arm = make_in_process_arm(task.arm);
    } catch (const NoSimulatorError& e) {
      return fail(kExitConfig, e.what());
    } catch (const std::exception& e) {
      return fail(kExitConfig, task.arm_file + ": " + e.what());
    }
    if (arm->hardware().dof() != trajectory.dof)
      return fail(kExitConfig, task.arm_file + ": joints: expected " + std::to_string(trajectory.dof) +
                                   " joints (the trajectory's columns), got " + std::to_string(arm->hardware().dof()));
    arm->reset(start.position_rad);
  }
  HardwareInterface& hardware = over_dds ? static_cast<HardwareInterface&>(*dds) : arm->hardware();
  if (arm) fk = [&arm](const JointVector& q) { return arm->end_effector_position_m(q); };

  const ControllerConfig config = base_controller_config(hardware, task, trajectory);
  const ControllerFactory factory(task, config);

  LoopConfig loop_config;
  loop_config.rate_hz = 1.0 / task.sample_period_s;
  loop_config.clock = options.realtime || over_dds ? ClockMode::kWallClock : ClockMode::kLockstep;
  loop_config.overrun_fault_ticks = task.overrun_fault_ticks;
  ControlLoop loop(hardware, loop_config);
  ControllerManager manager(loop);  // after the loop: destroyed before it
  RunTotals totals;
  TaskControllers controllers;
  Controller* primary = nullptr;
  const bool hold_fallback = use_hold_fallback(task, hardware, loop);
  if (hold_fallback) totals.fallback = kLoopHoldName;
  try {
    controllers = register_task_controllers(task, controller_name, factory, manager);
    primary = manager.find(controllers.registered.at(controller_name));
    const Status attached = loop.set_controller(primary);
    if (!attached) throw ConfigError(controller_name + ": " + attached.message);
    if (const auto fallback = controllers.registered.find(task.fallback);
        !hold_fallback && fallback != controllers.registered.end()) {
      try {
        manager.set_fallback(fallback->second);
        totals.fallback = fallback->second;
      } catch (const std::runtime_error& e) {
        // The default hold is a torque controller: a position-only robot runs without it.
        if (task.fallback_given) throw ConfigError(task.fallback_origin + ": fallback: " + e.what());
        std::fprintf(stderr, "purkinje: warning: no fallback controller (a fault stops the run): %s\n", e.what());
      }
    }
    loop.set_command_guard(command_bounds(task));
  } catch (const std::exception& e) {
    return fail(kExitConfig, e.what());
  }
  manager.set_loader([&factory](const std::string& path) { return factory.make(path); });
  if (resume) {
    try {
      const std::uint64_t restored = restore_controller_state(options.resume_dir, resume->progress, *primary);
      if (!resume->progress.state_file.empty()) totals.restored_state_fnv = hex64(restored);
    } catch (const CheckpointError& e) {
      return fail(kExitConfig, std::string("--resume: ") + e.what());
    }
  }

  // --- Outputs.
  const std::string out_dir =
      options.out_dir.empty() ? "runs/" + task.name + "-" + controller_name + "-" + timestamp() : options.out_dir;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return fail(kExitRuntime, out_dir + ": cannot create the output folder: " + ec.message());
  std::uint64_t task_fnv = resume ? resume->record.task_fnv : 0;  // the task as the run started
  if (!resume) {
    try {
      const RunRecord record = run_record_of(options, controller_name, task.trials, task.seed);
      write_run_record(out_dir, record);
      task_fnv = record.task_fnv;
    } catch (const std::exception& e) {
      return fail(kExitRuntime, e.what());
    }
  }

  std::vector<std::string> short_names(kJointShortNames.begin(), kJointShortNames.begin() + trajectory.dof);
  loop.set_reference(&reference);

  const auto delay_samples = static_cast<std::size_t>(std::lround(task.aligned_delay_s / task.sample_period_s));
  TrialMetrics metrics(kMaeJoints, delay_samples, task.samples_per_trial);
  MetricsObserver observer(metrics, arm.get());

  totals.trials_requested = task.trials;
  totals.telemetry_mode = to_string(options.telemetry);
  totals.clock = loop_config.clock == ClockMode::kWallClock ? "wall_clock" : "lockstep";
  totals.hal = over_dds ? "dds" : "sim";
  totals.results.reserve(task.trials);
  totals.max_torque_rate_nm_s = task.max_torque_rate_nm_s;
  totals.max_torque_step_nm = loop.command_guard().max_torque_step_nm();
  totals.overrun_fault_ticks = task.overrun_fault_ticks;
  totals.checkpoint_every_trials = task.checkpoint_every_trials;
  totals.resumes = resume ? resume->progress.resumes + 1 : 0;
  totals.resumed_at_trial = first_trial;
  RunEventLog events(loop.ticks_done(), task.samples_per_trial);

  try {
    const std::string trials_path = (fs::path(out_dir) / "trials.csv").string();
    std::unique_ptr<TrialsCsv> trials_csv = resume ? std::make_unique<TrialsCsv>(trials_path, task.name, first_trial)
                                                   : std::make_unique<TrialsCsv>(trials_path, task.name);
    for (const TrialsCsvRow& row : trials_csv->kept_rows()) {
      totals.results.push_back(row.result);
      totals.segments.push_back(reference.segment_of(row.trial));
    }
    totals.trials_completed = first_trial;
    auto ring = std::make_unique<TelemetryRing>();
    std::unique_ptr<TelemetryLogger> logger;
    if (options.telemetry != TelemetryMode::kNone) {
      // A resumed run's rows join telemetry.csv at its end, shifted to the whole run's ticks.
      logger = std::make_unique<TelemetryLogger>(
          *ring, (fs::path(out_dir) / (resume ? kResumedTelemetryName : "telemetry.csv")).string(), short_names);
      logger->start();
    }

    RtOptions rt_options;
    rt_options.enabled = options.realtime;
    const RtReport rt = apply_rt_options(rt_options);
    for (const std::string& w : rt.warnings) std::fprintf(stderr, "purkinje: warning: %s\n", w.c_str());
    if (options.realtime) std::fprintf(stderr, "purkinje: %s", format_rt_report(rt_options, rt).c_str());

    InterruptGuard interrupt_guard(loop);
    std::unique_ptr<ControlChannel> channel = open_control_channel(manager, loop, out_dir);
    if (over_dds) {
      // The loop stops on a HAL read error, so it starts only once state flows.
      const auto waited_since = std::chrono::steady_clock::now();
      bool have_state = false;
      while (!(have_state = dds->wait_for_state(0.05)) && g_interrupted == 0 &&
             std::chrono::duration<double>(std::chrono::steady_clock::now() - waited_since).count() <
                 dds_file.wait_for_state_s) {
      }
      if (g_interrupted != 0) {
        totals.interrupted = true;
      } else if (!have_state) {
        const std::string what = "no joint state on " + dds_file.dds.state_topic + " (domain " +
                                 std::to_string(dds_file.dds.domain_id) + ") within " +
                                 format_seconds(dds_file.wait_for_state_s) +
                                 ": is the robot (or purkinje sim-robot) running on the same domain and network?";
        totals.faults.push_back({0, 0, "stopped", "", "", what});
        totals.error = what;
      } else if (!hardware.supports(CommandMode::kPosition)) {
        std::fprintf(stderr, "purkinje: warning: the robot offers no position mode: trials start where the arm is\n");
      } else {
        std::uint64_t ticks = 0;
        const Status moved =
            approach_pose(loop, hardware, config, start.position_rad, dds_file.approach, task.sample_period_s, ticks);
        if (!moved) {
          totals.faults.push_back({0, loop.ticks_done(), "stopped", "", "", moved.message});
          totals.error = std::string("start approach: ") + moved.message;
        } else if (g_interrupted != 0) {
          totals.interrupted = true;
        }
        events.collect(manager, totals);
        loop.set_controller(primary);
        loop.reset_stats();
      }
    }
    std::unique_ptr<LiveTopics> live;
    if (over_dds && !dds_file.dds.live_topic_prefix.empty())
      live = std::make_unique<LiveTopics>(*dds, &observer, 1.0 / task.sample_period_s, dds_file.live_rate_hz);
    loop.set_observer(live ? static_cast<TickObserver*>(live.get()) : &observer);
    const std::uint64_t overruns_at_start = loop.overruns();
    const std::uint64_t ticks_at_start = loop.ticks_done();
    events.set_first_tick(ticks_at_start);
    // The loop counts this process's ticks; the whole run's are the checkpoint's plus those.
    const std::int64_t tick_offset =
        resume ? static_cast<std::int64_t>(resume->progress.ticks_done) - static_cast<std::int64_t>(ticks_at_start) : 0;
    const auto run_ticks_now = [&] { return static_cast<std::uint64_t>(static_cast<std::int64_t>(loop.ticks_done()) + tick_offset); };

    Progress progress(task.trials);
    TrialPerturbations previous;
    const auto wall_start = std::chrono::steady_clock::now();
    for (std::uint64_t trial = first_trial; trial < task.trials && totals.error.empty() && !totals.interrupted; ++trial) {
      if (manager.stop_requested()) {
        totals.interrupted = totals.stopped_by_request = true;
        break;
      }
      if (arm) {
        const TrialPerturbations now = task.perturbations_for(trial);
        arm->begin_trial(now, trial == first_trial ? nullptr : &previous);
        previous = now;
      }
      if (over_dds && loop.awaiting_resume()) {
        events.collect(manager, totals);
        std::uint64_t approach_ticks = 0;
        const Status moved = reapproach(loop, hardware, config, trajectory.sample(segments[trial], 0).position_rad,
                                        dds_file.approach, task.sample_period_s, trial, totals, approach_ticks);
        events.skip_ticks(approach_ticks);
        if (!moved) {
          totals.faults.push_back({trial, loop.ticks_done(), "stopped", "", "", moved.message});
          totals.error = std::string("re-approach: ") + moved.message;
          break;
        }
        if (g_interrupted != 0 || manager.stop_requested()) {  // the approach took the stop request
          totals.interrupted = true;
          totals.stopped_by_request = g_interrupted == 0;
          break;
        }
      }
      reference.begin_trial(trial, loop.ticks_done());
      metrics.begin_trial();
      const bool log_trial = logs_telemetry(options, trial, task.trials);
      loop.set_telemetry(log_trial ? ring.get() : nullptr);
      if (const ScheduledSwitch* s = task.switch_at(trial))
        schedule_switch(manager, *s, controllers.registered.at(s->controller), loop.ticks_done(), totals);

      const std::uint64_t overruns_before = loop.overruns();
      const std::uint64_t ticks_before = loop.ticks_done();
      const Status status = loop.run_ticks(task.samples_per_trial);
      events.collect(manager, totals);
      totals.simulated_time_s = static_cast<double>(loop.ticks_done() - ticks_at_start) * task.sample_period_s;
      if (!status) {
        totals.faults.push_back({trial, loop.ticks_done(), "stopped", "", "", status.message});
        totals.error = "trial " + std::to_string(trial) + ": " + status.message;
        break;
      }
      // A `ctl stop` after the trial's last tick lets it count; the loop's top then stops.
      if (g_interrupted != 0 || loop.ticks_done() - ticks_before < task.samples_per_trial) {
        totals.interrupted = true;  // the unfinished trial is not scored
        totals.stopped_by_request = g_interrupted == 0 && manager.stop_requested();
        break;
      }
      const TrialResult result = metrics.result();
      const std::string active = manager.active_name();
      trials_csv->append(trial, active.empty() ? kLoopHoldName : active, result, loop.overruns() - overruns_before,
                         trial_faults(totals, trial));
      totals.results.push_back(result);
      totals.segments.push_back(reference.segment_of(trial));
      totals.trials_completed = trial + 1;
      progress.update(trial + 1, result.mae_rad);
      // Between trials the loop is not ticking: the controller's state holds still to be saved.
      // The last trial's too: a finished run then has nothing left to resume.
      if (task.checkpoint_every_trials != 0 &&
          ((trial + 1) % task.checkpoint_every_trials == 0 || trial + 1 == task.trials)) {
        CheckpointProgress point;
        point.trials_done = trial + 1;
        point.ticks_done = run_ticks_now();
        point.seed = task.seed;
        point.task_fnv = task_fnv;
        point.resumes = totals.resumes;
        checkpoint_after_trial(out_dir, *primary, point, totals);
      }
      if (options.hooks != nullptr && !options.hooks->after_trial(trial + 1, totals)) {
        totals.interrupted = totals.stopped_by_request = true;
        break;
      }
    }
    totals.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    progress.finish();
    channel.reset();  // no request reaches the manager from here on
    events.collect(manager, totals);
    totals.controllers = manager.snapshot().loaded;
    loop.set_telemetry(nullptr);
    if (logger) {
      logger->stop();
      totals.telemetry_rows = logger->rows_written();
      if (resume) {
        try {
          merge_resumed_telemetry(out_dir, resume->progress.ticks_done, tick_offset, task.sample_period_s);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "purkinje: warning: telemetry of the resumed run left in %s: %s\n",
                       kResumedTelemetryName, e.what());
        }
      }
    }
    if (resume) shift_to_whole_run(totals, first_trial, tick_offset);
    record_estop(loop, first_trial, ticks_at_start, tick_offset, task.samples_per_trial, controller_name, totals);
    if (totals.estopped)
      std::fprintf(stderr, "purkinje: emergency stop at trial %llu (tick %llu): the arm was held from then on\n",
                   static_cast<unsigned long long>(totals.estop_trial), static_cast<unsigned long long>(totals.estop_tick));
    totals.overruns = loop.overruns() - overruns_at_start;
    totals.stale_ticks = loop.stale_ticks();
    if (totals.stale_ticks > 0)
      std::fprintf(stderr, "purkinje: warning: no fresh state for %llu ticks; the loop held (see summary.json faults)\n",
                   static_cast<unsigned long long>(totals.stale_ticks));
    if (over_dds) record_dds(dds_file, cyclonedds_uri, *dds, totals);
    totals.telemetry_dropped = loop.telemetry_dropped();
    totals.controller_state_saved = primary->save_state((fs::path(out_dir) / "controller_state.bin").string());

    write_file_atomically((fs::path(out_dir) / "summary.json").string(),
                          summary_json(task, controller_name, controllers.primary, rt, loop.stats(), totals));
    if (options.hooks != nullptr) options.hooks->finished(totals);

    if (totals.trials_completed > 0) {
      if (!gnuplot_available()) {
        std::fprintf(stderr, "purkinje: warning: gnuplot not found (Debian: gnuplot-nox); plots skipped\n");
      } else {
        std::vector<TrialTrace> traces;
        if (options.telemetry != TelemetryMode::kNone && totals.telemetry_rows > 0) {
          std::vector<std::uint64_t> wanted = {0};
          if (totals.trials_completed > 1) wanted.push_back(totals.trials_completed - 1);
          traces = read_telemetry_traces((fs::path(out_dir) / "telemetry.csv").string(), wanted,
                                         task.samples_per_trial, task.sample_period_s, short_names);
        }
        std::string warning;
        make_plots(fs::absolute(out_dir).string(), fs::absolute(fs::path(out_dir) / "trials.csv").string(), traces,
                   fk, short_names, warning);
        if (!warning.empty()) std::fprintf(stderr, "purkinje: warning: %s\n", warning.c_str());
      }
    }
    std::fprintf(stderr, "purkinje: %s%llu/%llu trials of %s with %s in %.1f s (%.1fx real time); MAE first %.4f, last %.4f rad; %s\n",
                 totals.interrupted ? "interrupted after " : "",
                 static_cast<unsigned long long>(totals.trials_completed),
                 static_cast<unsigned long long>(totals.trials_requested), task.name.c_str(), controller_name.c_str(),
                 totals.wall_time_s, totals.wall_time_s > 0 ? totals.simulated_time_s / totals.wall_time_s : 0.0,
                 mean_mae(totals.results, 1, true, false), mean_mae(totals.results, 1, false, false), out_dir.c_str());
  } catch (const std::exception& e) {
    return fail(kExitRuntime, e.what());
  }
  if (!totals.error.empty()) return fail(kExitRuntime, "run: " + totals.error);
  // A `ctl stop` is the user's wish, not an interruption: the run ends as it should.
  return totals.interrupted && !totals.stopped_by_request ? kExitInterrupted : 0;
}

}  // namespace purkinje::app
