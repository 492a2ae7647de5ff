// A task file (config/tasks/*.yaml): the arm, the trajectory, the trial order, the
// perturbation schedule and the controllers' parameters.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "purkinje/plugin_api/parameters.hpp"
#include "purkinje/sim/arm_config.hpp"

namespace purkinje::app {

enum class TrialOrder { kSequential, kRandomSegment };

struct TrialRange {  // inclusive, 0-based trial numbers
  std::uint64_t first = 0;
  std::uint64_t last = 0;
  bool contains(std::uint64_t trial) const { return trial >= first && trial <= last; }
};

struct ScheduledPerturbation {
  TrialRange trials;
  std::variant<sim::Payload, sim::ElasticBand, sim::Push, sim::Block, sim::Guide> what;
  std::string origin;  // file:line:col
};

// The perturbations in effect during one trial (the last listed wins on overlap).
struct TrialPerturbations {
  std::optional<sim::Payload> payload;
  std::optional<sim::ElasticBand> elastic_band;
  std::optional<sim::Push> push;
  std::optional<sim::Block> block;
  std::optional<sim::Guide> guide;
};

// A switch of controller the task schedules: from `trial` on, `controller` is in charge.
struct ScheduledSwitch {
  std::uint64_t trial = 0;
  std::string controller;  // plugin name or path, as `controller:`
  std::string origin;      // file:line:col
};

// Default torque-rate bound: libfranka's kMaxTorqueRate, 2 N m per 2 ms tick (see task_config.cpp).
inline constexpr double kDefaultMaxTorqueRateNmS = 1000.0;

// Seeds up to 2^53: summary.json records the seed, and JSON readers hold numbers as doubles.
inline constexpr std::int64_t kMaxSeed = std::int64_t{1} << 53;

struct TaskConfig {
  std::string file;
  std::string name;
  std::string arm_file;
  sim::ArmConfig arm;
  std::string position_path;
  std::string velocity_path;  // empty: finite differences
  double sample_period_s = 0.002;
  std::size_t samples_per_trial = 1000;
  TrialOrder order = TrialOrder::kSequential;
  std::size_t segments = 1;
  std::uint64_t trials = 1;
  std::uint64_t seed = 1234;
  double aligned_delay_s = 0.05;
  std::vector<ScheduledPerturbation> perturbations;
  std::string controller;
  // Takes over from a faulting controller; empty: none (the loop's own hold, and the run stops).
  std::string fallback = "hold";
  std::string fallback_origin;   // file:line:col of the key
  bool fallback_given = false;   // false: the default, which a run may go without
  std::vector<ScheduledSwitch> switches;  // by trial, ascending
  // The loop's command guard (0: no rate limit) and overrun fault (0: off).
  double max_torque_rate_nm_s = kDefaultMaxTorqueRateNmS;
  std::uint32_t overrun_fault_ticks = 10;
  // `checkpoint: {every_trials: N}`: the learned state and progress saved every N trials (0: off).
  // 100: the cerebellum's checkpoint (144 MB written, synced and hashed) takes ~1.6 s, about 1 %
  // of 100 trials' run, and a crash costs at most 100 trials, recomputed on resume.
  std::uint64_t checkpoint_every_trials = 100;
  std::map<std::string, ParameterSet> controllers;
  std::map<std::string, std::string> controller_origins;  // block name -> file:line:col of its key
  // The same values in file order, for the record in summary.json.
  std::map<std::string, std::vector<std::pair<std::string, ParameterSet::Value>>> controller_values;

  TrialPerturbations perturbations_for(std::uint64_t trial) const;
  // The switch scheduled at the start of `trial`; null when none.
  const ScheduledSwitch* switch_at(std::uint64_t trial) const;
  // The plugin's parameters (empty set if the task lists none for it).
  ParameterSet parameters_for(const std::string& controller_name) const;
};

// Throws ConfigError naming file:line:col, key and the expected form.
TaskConfig load_task(const std::string& path);

const char* to_string(TrialOrder order);

}  // namespace purkinje::app
