// `purkinje bench cerebellum`: the cerebellar controller alone, fed the circle task's desired
// trajectory and a lagged, noisy actual state (so the error and the CF activity are those of
// a closed loop), timed per tick with the thread's CPU clock beside the wall clock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "purkinje/cerebellar/cerebellum_engine.hpp"
#include "purkinje/cerebellar/network_shape.hpp"

namespace purkinje::cerebellar {

struct CerebellumBenchOptions {
  double seconds = 10.0;  // simulated
  EngineKind engine = EngineKind::kFast;
  std::string position_file;  // empty: the circle task's files in config/trajectories
  std::string velocity_file;
  // The actual state: the desired one `lag_s` late plus uniform noise of +-noise_rad, so the
  // error is of the order of a closed loop's early trials.
  double lag_s = 0.07;
  double noise_rad = 0.005;
  std::uint64_t seed = 1234;
  // Worst case: this many CF bursts in every micro-complex at once, 100 steps apart.
  std::size_t worst_case_bursts = 10;
};

struct TickTimes {
  double p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
};

struct CerebellumBenchResult {
  std::string engine;
  NetworkShape shape;
  std::size_t gc = 0, pc = 0, synapses = 0;
  double seconds = 0;
  std::size_t steps = 0;
  double build_s = 0;           // configure: the network built and ready
  double rt_factor = 0;         // simulated s per thread-CPU s of update()
  double rt_factor_wall = 0;    // simulated s per wall s of update()
  TickTimes cpu, wall;
  double peak_rss_mb = 0;       // getrusage, the whole process
  double spikes_per_s_mf = 0, spikes_per_s_gc = 0, spikes_per_s_pc = 0, spikes_per_s_dcn = 0, spikes_per_s_cf = 0;
  double mean_abs_error = 0;    // of the instructive signal
  std::size_t gc_classes_max = 0;  // fast engine
  // Worst case: the ticks carrying a CF burst in all micro-complexes (and those after it).
  double worst_tick_cpu_us = 0, worst_tick_wall_us = 0, worst_tick_median_cpu_us = 0;
  std::uint64_t worst_ltd_updates_per_burst = 0;
  std::uint64_t ltd_history_overflows = 0;
};

// Off-RT; throws ConfigError naming the file and line on a bad trajectory.
CerebellumBenchResult run_cerebellum_bench(const CerebellumBenchOptions& options);
std::string to_json(const CerebellumBenchResult& result);
std::string to_text(const CerebellumBenchResult& result);

// Instructions executed inside CerebellarController::update(), counted by valgrind's callgrind
// (collection on only inside update()), a figure machine load does not move.
struct InstructionCount {
  std::uint64_t instructions = 0;
  std::size_t ticks = 0;
  double per_tick = 0;
};
// Off-RT: runs `command` (a bench that calls update() `ticks` times, no other updates; argv, no shell) under
// valgrind --tool=callgrind; throws ResourceError when valgrind fails or is missing.
InstructionCount count_update_instructions(const std::vector<std::string>& command, std::size_t ticks);

}  // namespace purkinje::cerebellar
