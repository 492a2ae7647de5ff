#include "experiment/sweep_command.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "config/exit_code.hpp"
#include "experiment/sweep_plan.hpp"
#include "experiment/sweep_report.hpp"
#include "run/run_task.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

std::string command_line(const SweepOptions& o) {
  return "purkinje experiment sweep " + o.sweep_file + " " + executor_flags(o.executor) + (o.resume ? " --resume" : "");
}

// sbatch --mem for a stage that makes `need` resident: half as much again for what the check does
// not see (the run's rings and outputs, allocator slack), in whole MiB.
std::string memory_request(std::uint64_t need_bytes) {
  constexpr std::uint64_t kMiB = 1u << 20;
  return std::to_string((need_bytes + need_bytes / 2 + kMiB - 1) / kMiB) + "M";
}

int exit_code_of(const std::vector<StageOutcome>& outcomes) {
  int code = 0;
  for (const StageOutcome& o : outcomes) {
    if (o.why == "not run: interrupted") return kExitInterrupted;
    if (!o.ok) code = 1;
  }
  return code;
}

}  // namespace

int experiment_sweep(const SweepOptions& options) {
  std::string out_dir = options.out_dir;
  if (out_dir.empty()) out_dir = "runs/sweep-" + fs::path(options.sweep_file).stem().string() + "-" + timestamp();
  SweepPlan sweep;
  ExecutorOptions executor = options.executor;
  std::vector<StageOutcome> outcomes;
  const auto start = std::chrono::steady_clock::now();
  double wall_before_s = 0.0;
  try {
    // Every point's files are read as the stages will read them before anything is created.
    sweep = make_sweep_plan(load_sweep(options.sweep_file), out_dir);
    executor.slurm = sweep.sweep.slurm;
    if (executor.slurm.memory.empty() && executor.memory.empty() && sweep.stage_memory_bytes > 0)
      executor.slurm.memory = memory_request(sweep.stage_memory_bytes);
    fs::create_directories(out_dir);
    fs::copy_file(options.sweep_file, fs::path(out_dir) / "sweep.yaml", fs::copy_options::overwrite_existing);
    const std::vector<StageOutcome> before =
        options.resume ? finished_stages(sweep.plan, out_dir) : std::vector<StageOutcome>{};
    wall_before_s = options.resume ? recorded_wall_s(out_dir) : 0.0;
    std::fprintf(stderr, "purkinje: experiment sweep: %zu points x %zu seeds = %zu stages, %s, into %s\n",
                 sweep.points.size(), sweep.seeds.size(), sweep.plan.stages.size(), executor_label(executor).c_str(),
                 out_dir.c_str());
    outcomes = execute_stages(sweep.plan, out_dir, executor, before);
  } catch (const fs::filesystem_error& e) {
    return report_error(ResourceError(e.what()));
  } catch (const std::exception& e) {
    return report_error(e);
  }
  const double wall_s = wall_before_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  save_outcomes(outcomes, wall_s, out_dir);
  for (const std::string& w : write_sweep_report(sweep, outcomes, out_dir, command_line(options), wall_s))
    std::fprintf(stderr, "purkinje: warning: %s\n", w.c_str());
  const int code = exit_code_of(outcomes);
  std::fprintf(stderr, "purkinje: %s in %.0f s: %s\n", code == 0 ? "sweep done" : "sweep done with FAILED stages", wall_s,
               (fs::path(out_dir) / "SWEEP.md").string().c_str());
  return code;
}

void add_sweep_command(CLI::App& experiment) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* sweep = experiment.add_subcommand(
      "sweep", "A parameter study from a sweep file: a stage per point and seed; writes SWEEP.md, sweep.csv, results/*.png");
  sweep->add_option("SWEEP.yaml", options->sweep_file, "The sweep file (docs/sweeps.md)")->required();
  sweep->add_option("--out", options->out_dir, "Output folder (default: runs/sweep-<name>-<timestamp>)");
  sweep->add_flag("--resume", options->resume, "Keep the stages --out records as done; run the others");
  add_executor_options(*sweep, options->executor);
  sweep->callback([options] { exit_with(experiment_sweep(*options)); });
}

}  // namespace purkinje::app
