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
#include "purkinje/types/error.hpp"
#include "run/run_task.hpp"

namespace purkinje::app {

namespace {

using WriteReport = std::function<std::vector<std::string>(const std::vector<StageOutcome>&, const ReportRun&)>;

// Runs a plan's stages into out_dir (or keeps them: --resume, --report-only), then its report.
int run_experiment(const std::string& name, const ExperimentOptions& options, const std::string& out_dir,
                   const Plan& plan, const WriteReport& write) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "purkinje: %s: cannot create the output folder: %s\n", out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  const std::string program = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) {
    std::fprintf(stderr, "purkinje: /proc/self/exe: cannot find this program to run the stages: %s\n", ec.message().c_str());
    return 1;
  }
  std::fprintf(stderr, "purkinje: experiment %s%s: %zu stages, %d at a time, into %s\n", name.c_str(),
               options.quick ? " --quick" : "", plan.stages.size(), options.jobs, out_dir.c_str());
  const auto start = std::chrono::steady_clock::now();
  // --resume: a stage stages.csv records as ok keeps its results (an interrupted or extended
  // experiment goes on from there); the wall time adds up over the invocations.
  const std::vector<StageOutcome> before =
      options.report_only || options.resume ? finished_stages(plan, out_dir) : std::vector<StageOutcome>{};
  const double wall_before_s = options.resume ? recorded_wall_s(out_dir) : 0.0;
  const std::vector<StageOutcome> outcomes =
      options.report_only ? before : run_stages(plan, program, out_dir, options.jobs, before);
  ReportRun run;
  run.command = "purkinje experiment " + name + (options.quick ? " --quick" : "") + " --jobs " +
                std::to_string(options.jobs) + (options.resume ? " --resume" : "");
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
  cmd->add_option("--jobs", options->jobs, "Stages run in parallel (child processes)")->check(CLI::Range(1, 64));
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
}

}  // namespace purkinje::app
