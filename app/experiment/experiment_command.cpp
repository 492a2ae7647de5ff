#include "experiment/experiment_command.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "config/config_paths.hpp"
#include "config/exit_code.hpp"
#include "experiment/compliance_plan.hpp"
#include "experiment/compliance_report.hpp"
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
  if (e.executor != "slurm") return std::to_string(e.jobs) + " at a time";
  const std::string memory = e.memory.empty() ? e.slurm.memory : e.memory;
  return "as a Slurm job array" + (memory.empty() ? std::string() : ", --mem=" + memory + " per stage");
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

namespace {

using WriteReport = std::function<std::vector<std::string>(const std::vector<StageOutcome>&, const ReportRun&)>;

// Runs a plan's stages into out_dir (or keeps them: --resume, --report-only), then its report.
int run_experiment(const std::string& name, const ExperimentOptions& options, const std::string& out_dir,
                   const Plan& plan, const WriteReport& write) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "purkinje: %s: cannot create the output folder: %s\n", out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  std::fprintf(stderr, "purkinje: experiment %s%s: %zu stages, %s, into %s\n", name.c_str(),
               options.quick ? " --quick" : "", plan.stages.size(), executor_label(options.executor).c_str(),
               out_dir.c_str());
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
  run.command = "purkinje experiment " + name + (options.quick ? " --quick" : "") + " " +
                executor_flags(options.executor) + (options.resume ? " --resume" : "");
  run.wall_s = wall_before_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.report_only) run.wall_s = recorded_wall_s(out_dir);
  else save_outcomes(outcomes, run.wall_s, out_dir);
  std::vector<std::string> warnings;
  try {
    warnings = write(outcomes, run);
  } catch (const std::exception& e) {
    return report_error(e);
  }
  for (const std::string& w : warnings) std::fprintf(stderr, "purkinje: warning: %s\n", w.c_str());
  bool all_ok = true;
  for (const StageOutcome& o : outcomes) all_ok = all_ok && o.ok;
  std::fprintf(stderr, "purkinje: %s in %.0f s: %s\n", all_ok ? "experiment done" : "experiment done with FAILED stages",
               run.wall_s, (fs::path(out_dir) / "RESULTS.md").string().c_str());
  return all_ok ? 0 : 1;
}

std::string out_dir_or(const ExperimentOptions& options, const std::string& stem) {
  return options.out_dir.empty() ? "runs/" + stem + "-" + timestamp() : options.out_dir;
}

}  // namespace

int experiment_paper(const ExperimentOptions& options) {
  const std::string out_dir = out_dir_or(options, "paper");
  Plan plan;
  try {
    plan = make_plan(config_dir(), out_dir, options.quick);
  } catch (const std::exception& e) {
    return report_error(e);
  }
  return run_experiment("paper", options, out_dir, plan, [&](const std::vector<StageOutcome>& o, const ReportRun& r) {
    return write_report(plan, o, out_dir, r);
  });
}

int experiment_compliance(const ExperimentOptions& options) {
  const std::string out_dir = out_dir_or(options, "compliance");
  CompliancePlan plan;
  try {
    plan = make_compliance_plan(config_dir(), out_dir, options.quick);
  } catch (const std::exception& e) {
    return report_error(e);
  }
  return run_experiment("compliance", options, out_dir, plan.plan,
                        [&](const std::vector<StageOutcome>& o, const ReportRun& r) {
                          return write_compliance_report(plan, o, out_dir, r);
                        });
}

namespace {

// An experiment's subcommand: its options, then `run` on them.
void add_experiment(CLI::App* experiment, const char* name, const char* help, const char* quick_help,
                    int (*run)(const ExperimentOptions&)) {
  auto options = std::make_shared<ExperimentOptions>();
  CLI::App* cmd = experiment->add_subcommand(name, help);
  cmd->add_option("--out", options->out_dir, std::string("Output folder (default: runs/") + name + "-<timestamp>)");
  cmd->add_flag("--quick", options->quick, quick_help);
  add_executor_options(*cmd, options->executor);
  cmd->add_flag("--report-only", options->report_only, "Only rewrite RESULTS.md from the stages already in --out");
  cmd->add_flag("--resume", options->resume, "Keep the stages --out records as done; run the others");
  cmd->callback([options, run] { exit_with(run(*options)); });
}

}  // namespace

void add_experiment_commands(CLI::App& app) {
  CLI::App* experiment = app.add_subcommand("experiment", "Reproduce a paper's experiments");
  experiment->require_subcommand(1);
  add_experiment(experiment, "paper",
                 "Abadia et al. Sec. III on the simulated arm, both controllers; writes RESULTS.md and results/*.png",
                 "A short version (few trials, a reduced network), for CI", experiment_paper);
  add_experiment(experiment, "compliance",
                 "Stiffness, contact force and the accuracy-compliance frontier per controller; writes RESULTS.md",
                 "A short version (two PID scales, one point, few learning trials), for CI", experiment_compliance);
  add_sweep_command(*experiment);
}

}  // namespace purkinje::app
