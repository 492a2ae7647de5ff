// summary.json: the resolved configuration, versions and the run's totals.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "config/task_config.hpp"
#include "purkinje/loop/tick_stats.hpp"
#include "purkinje/services/plugin_loader.hpp"
#include "purkinje/services/rt_setup.hpp"
#include "trial/trial_metrics.hpp"

namespace purkinje::app {

// A loop event worth the record (stale state and its end, a controller fault, a switch),
// or the error that stopped the run (kind "stopped").
struct RunFault {
  std::uint64_t trial = 0;
  std::uint64_t tick = 0;
  std::string kind;  // SwitchKind's name, or "stopped"
  std::string from, to;
  std::string what;
};

struct RunTotals {
  std::uint64_t trials_requested = 0;
  std::uint64_t trials_completed = 0;
  bool interrupted = false;
  std::string error;  // runtime failure, empty when none
  double wall_time_s = 0.0;
  double simulated_time_s = 0.0;
  std::uint64_t overruns = 0;
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t telemetry_rows = 0;
  std::string telemetry_error;  // why telemetry.csv stopped (a full disk); empty: it did not
  std::string telemetry_mode;
  std::string clock;
  bool controller_state_saved = false;
  std::vector<TrialResult> results;
  std::vector<std::uint32_t> segments;  // the segment each completed trial played
  std::string hal = "sim";               // sim | dds
  std::vector<RunFault> faults;  // the events but requested switches, and the error that stopped the run
  std::vector<RunFault> events;  // every loop event: switches, faults, stale state
  std::uint64_t events_unrecorded = 0;  // left the manager's history before they were collected
  std::uint64_t events_dropped = 0;     // the loop's ring was full
  bool stopped_by_request = false;      // `purkinje ctl ... stop`
  // The controllers registered for the run (the task's, then any `ctl load`ed), the fallback
  // ("" none) and the command guard's bound.
  std::vector<std::string> controllers;
  std::string fallback;
  double max_torque_rate_nm_s = 0.0;
  double max_torque_step_nm = 0.0;
  std::uint32_t overrun_fault_ticks = 0;
  std::uint64_t stale_ticks = 0;  // ticks the loop held because the HAL had no fresh state
  // `purkinje ctl ... estop`: latched at this trial and tick, the loop held from then on.
  bool estopped = false;
  std::uint64_t estop_trial = 0;
  std::uint64_t estop_tick = 0;
  // --resume: the trials before this one came from the checkpoint (0: a fresh run), and
  // how many times the run was resumed.
  std::uint64_t resumed_at_trial = 0;
  std::uint64_t resumes = 0;
  std::uint64_t checkpoints_written = 0;
  std::uint64_t checkpoint_every_trials = 0;
  // FNV-1a 64 of the state the controller holds after --resume restored it, saved again.
  std::string restored_state_fnv;
  // Over DDS: the wire configuration and the backend's counters, by name.
  std::vector<std::pair<std::string, std::string>> dds_settings;
  std::vector<std::pair<std::string, std::uint64_t>> dds_counters;
};

std::string summary_json(const TaskConfig& task, const std::string& controller, const PluginInfo& plugin,
                         const RtReport& rt, const TickStats& ticks, const RunTotals& totals);

// Mean MAE over the first / last `n` of `results` (fewer if there are fewer).
double mean_mae(const std::vector<TrialResult>& results, std::size_t n, bool first, bool aligned);

}  // namespace purkinje::app
