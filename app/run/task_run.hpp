// The third step of a run, and the last: the loop and its controllers on the run's arm, then
// the outputs, the trials and the wrap-up, each a call of its own so a test can drive a run
// in-process (tests/app/run/test_run_steps.cpp, on the mock HAL):
//
//   RunInput input = read_run_input(options);       // run_input.hpp
//   RunHardware hardware = open_hardware(input);    // run_hardware.hpp
//   TaskRun run(std::move(input), hardware);     // controllers registered, loop ready
//   run.open_outputs();                             // --out folder, run record, trials.csv, telemetry
//   run.run_trials();                               // the start approach (DDS), the trials, checkpoints
//   run.finish();                                   // summary.json, controller_state.bin, plots
//
// Everything here is off-RT; the RT path is the loop's, with the reference and the observer.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "purkinje/loop/control_loop.hpp"
#include "purkinje/services/controller_manager.hpp"
#include "purkinje/services/plugin_loader.hpp"
#include "purkinje/services/rt_setup.hpp"
#include "purkinje/services/telemetry_logger.hpp"
#include "run/controller_factory.hpp"
#include "run/live_topics.hpp"
#include "run/run_events.hpp"
#include "run/run_hardware.hpp"
#include "run/run_input.hpp"
#include "run/run_summary.hpp"
#include "run/trials_csv.hpp"
#include "trial/metrics_observer.hpp"
#include "trial/trial_metrics.hpp"
#include "trial/trial_reference.hpp"

namespace purkinje::app {

class InterruptGuard;
class MemoryWatchdog;
class Progress;
class RunFolder;

class TaskRun {
 public:
  // Loads, configures and registers the task's controllers (its controller, fallback and
  // scheduled switches) on a loop over `hardware`, which must outlive the run; on
  // --resume takes the folder (run_folder.hpp) and restores the checkpoint's learned state.
  // Throws ConfigError, SwitchError, CheckpointError ("--resume: ..."), RunFolderError.
  TaskRun(RunInput input, RunHardware& hardware);
  ~TaskRun();
  TaskRun(const TaskRun&) = delete;
  TaskRun& operator=(const TaskRun&) = delete;

  // The output folder (created and held: run_folder.hpp; one with an earlier run's outputs
  // refused unless RunOptions::replace), the run record (a fresh run), trials.csv (resumed:
  // cut back to the checkpoint) and the telemetry logger. Throws RunFolderError,
  // ResourceError, CheckpointError.
  void open_outputs();
  // Ctrl-C, the control socket and, over DDS, the wait for state and the move to the start
  // pose; then the trials, each scored into trials.csv and checkpointed every N. A loop that
  // stops on a fault ends the trials with totals().error set; it does not throw.
  void run_trials();
  // The run's totals into summary.json, the learned state, the telemetry merged (resumed),
  // the plots and the closing line on stderr.
  void finish();

  // 0 done (also after `ctl stop`), 1 the loop stopped on a fault, 130 interrupted.
  int exit_code() const;
  const RunTotals& totals() const { return totals_; }
  const std::string& out_dir() const { return out_dir_; }
  const RunInput& input() const { return in_; }
  ControlLoop& loop() { return loop_; }
  ControllerManager& manager() { return manager_; }

 private:
  void register_controllers();
  void register_controller(const std::string& spec, const std::string& where);
  void set_fallback();
  void hold_folder();
  void restore_state();
  void init_totals();
  void open_telemetry();
  void apply_realtime();
  void approach_start_pose();
  bool wait_for_dds_state();
  void move_to_start();
  bool reapproach_if_held(std::uint64_t trial);
  bool run_trial(std::uint64_t trial, TrialPerturbations& previous, Progress& progress);
  void record_memory_fault(std::uint64_t trial);
  void begin_trial(std::uint64_t trial, TrialPerturbations& previous);
  void score_trial(std::uint64_t trial, std::uint64_t overruns_before, Progress& progress);
  void checkpoint(std::uint64_t trials_done);
  void collect_telemetry();
  void record_estop();
  void write_summary();
  void plot();
  std::uint64_t run_ticks_now() const;

  RunInput in_;
  RunHardware& hw_;
  TrialReference reference_;
  ControllerConfig base_config_;
  ControllerFactory factory_;
  LoopConfig loop_config_;
  ControlLoop loop_;
  ControllerManager manager_;  // after the loop: destroyed before it
  RunTotals totals_;
  std::map<std::string, std::string> registered_;  // as the task names it -> registry name
  PluginInfo primary_info_;
  Controller* primary_ = nullptr;
  TrialMetrics metrics_;
  MetricsObserver observer_;
  RunEventLog events_;
  std::vector<std::string> short_names_;
  std::string out_dir_;
  std::unique_ptr<RunFolder> folder_;  // held until the run's last file is written
  std::uint64_t task_fnv_ = 0;  // of the task as the run started
  std::unique_ptr<TrialsCsv> trials_csv_;
  std::unique_ptr<TelemetryRing> ring_;
  std::unique_ptr<TelemetryLogger> logger_;
  RtReport rt_;
  std::unique_ptr<InterruptGuard> interrupt_;  // from the trials to the end of the wrap-up
  std::unique_ptr<MemoryWatchdog> watchdog_;   // while the trials run
  std::unique_ptr<LiveTopics> live_;           // over DDS with live topics: wraps observer_
  std::uint64_t overruns_at_start_ = 0;
  std::uint64_t ticks_at_start_ = 0;
  std::int64_t tick_offset_ = 0;  // the whole run's ticks minus this process's loop's
};

}  // namespace purkinje::app
