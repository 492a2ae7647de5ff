#include "experiment/experiment_command.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "config/config_paths.hpp"
#include "config/exit_code.hpp"
#include "experiment/plan.hpp"
#include "experiment/report.hpp"
#include "experiment/runner.hpp"
#include "experiment/slurm_runner.hpp"
#include "experiment/sweep_command.hpp"
#include "purkinje/types/error.hpp"
#include "run/run_task.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

SlurmResources resources_of(const ExecutorOptions& e) {
  SlurmResources r = e.slurm;
  if (e.cpus_per_stage > 0) r.cpus_per_stage = e.cpus_per_stage;
  if (!e.memory.empty()) r.memory = e.memory;
  if (!e.time_limit.empty()) r.time_limit = e.time_limit;
  r.options.insert(r.options.end(), e.sbatch_options.begin(), e.sbatch_options.end());
  return r;
}

// This program, which each stage runs as `purkinje run` (on a cluster: at the same path on every node).
std::string this_program() {
  std::error_code ec;
  const std::string program = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw ResourceError("/proc/self/exe: cannot find this program to run the stages: " + ec.message());
  return program;
}

}  // namespace

std::string executor_label(const ExecutorOptions& e) {
  return e.executor == "slurm" ? "as a Slurm job array" : std::to_string(e.jobs) + " at a time";
}

std::string executor_flags(const ExecutorOptions& e) {
  return e.executor == "slurm" ? "--executor slurm" : "--jobs " + std::to_string(e.jobs);
}

std::vector<StageOutcome> execute_stages(const Plan& plan, const std::string& out_dir, const ExecutorOptions& executor,
                                         const std::vector<StageOutcome>& done_before) {
  if (executor.executor == "slurm")
    return run_stages_on_slurm(plan, this_program(), out_dir, resources_of(executor), done_before);
  return run_stages(plan, this_program(), out_dir, executor.jobs, done_before);
}

void add_executor_options(CLI::App& command, ExecutorOptions& e) {
  command.add_option("--jobs", e.jobs, "Stages run in parallel here (--executor local)")->check(CLI::Range(1, 64));
  command.add_option("--executor", e.executor, "Where the stages run: local child processes or a Slurm job array")
      ->check(CLI::IsMember({"local", "slurm"}));
  command.add_option("--cpus-per-stage", e.cpus_per_stage, "Slurm: CPUs per stage (sbatch --cpus-per-task)")
      ->check(CLI::Range(1, 1024));
  command.add_option("--mem-per-stage", e.memory, "Slurm: memory per stage (sbatch --mem, e.g. 4G)");
  command.add_option("--time-per-stage", e.time_limit, "Slurm: time limit per stage (sbatch --time, e.g. 01:00:00)");
  command.add_option("--sbatch-option", e.sbatch_options, "Slurm: a further sbatch option, one argument (repeatable)")
      ->allow_extra_args(false);
}

int experiment_paper(const ExperimentOptions& options) {
  std::string out_dir = options.out_dir;
  if (out_dir.empty()) out_dir = "runs/paper-" + timestamp();
  Plan plan;
  try {
    plan = make_plan(config_dir(), out_dir, options.quick);
  } catch (const std::exception& e) {
    return report_error(e);
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "purkinje: %s: cannot create the output folder: %s\n", out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  std::fprintf(stderr, "purkinje: experiment paper%s: %zu stages, %s, into %s\n", options.quick ? " --quick" : "",
               plan.stages.size(), executor_label(options.executor).c_str(), out_dir.c_str());
  const auto start = std::chrono::steady_clock::now();
  // --resume: a stage stages.csv records as ok keeps its results (an interrupted or extended
  // experiment goes on from there); the wall time adds up over the invocations.
  const std::vector<StageOutcome> before =
      options.report_only || options.resume ? finished_stages(plan, out_dir) : std::vector<StageOutcome>{};
  const double wall_before_s = options.resume ? recorded_wall_s(out_dir) : 0.0;
  std::vector<StageOutcome> outcomes;
  try {
    outcomes = options.report_only ? before : execute_stages(plan, out_dir, options.executor, before);
  } catch (const std::exception& e) {
    return report_error(e);
  }
  ReportRun run;
  run.command = std::string("purkinje experiment paper") + (options.quick ? " --quick" : "") + " " +
                executor_flags(options.executor) + (options.resume ? " --resume" : "");
  run.wall_s = wall_before_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.report_only) run.wall_s = recorded_wall_s(out_dir);
  else save_outcomes(outcomes, run.wall_s, out_dir);
  const std::vector<std::string> warnings = write_report(plan, outcomes, out_dir, run);
  for (const std::string& w : warnings) std::fprintf(stderr, "purkinje: warning: %s\n", w.c_str());
  bool all_ok = true;
  for (const StageOutcome& o : outcomes) all_ok = all_ok && o.ok;
  std::fprintf(stderr, "purkinje: %s in %.0f s: %s\n", all_ok ? "experiment done" : "experiment done with FAILED stages",
               run.wall_s, (fs::path(out_dir) / "RESULTS.md").string().c_str());
  return all_ok ? 0 : 1;
}

void add_experiment_commands(CLI::App& app) {
  auto options = std::make_shared<ExperimentOptions>();
  CLI::App* experiment = app.add_subcommand("experiment", "Reproduce a paper's experiments");
  experiment->require_subcommand(1);
  CLI::App* paper = experiment->add_subcommand(
      "paper", "Abadia et al. Sec. III on the simulated arm, both controllers; writes RESULTS.md and results/*.png");
  paper->add_option("--out", options->out_dir, "Output folder (default: runs/paper-<timestamp>)");
  paper->add_flag("--quick", options->quick, "A short version (few trials, a reduced network), for CI");
  add_executor_options(*paper, options->executor);
  paper->add_flag("--report-only", options->report_only, "Only rewrite RESULTS.md from the stages already in --out");
  paper->add_flag("--resume", options->resume, "Keep the stages --out records as done; run the others");
  paper->callback([options] { exit_with(experiment_paper(*options)); });
  add_sweep_command(*experiment);
}

}  // namespace purkinje::app
