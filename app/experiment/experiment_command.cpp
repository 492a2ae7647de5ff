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
#include "purkinje/types/error.hpp"
#include "run/run_task.hpp"

namespace purkinje::app {

int experiment_paper(const ExperimentOptions& options) {
  namespace fs = std::filesystem;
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
  const std::string program = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) {
    std::fprintf(stderr, "purkinje: /proc/self/exe: cannot find this program to run the stages: %s\n", ec.message().c_str());
    return 1;
  }
  std::fprintf(stderr, "purkinje: experiment paper%s: %zu stages, %d at a time, into %s\n", options.quick ? " --quick" : "",
               plan.stages.size(), options.jobs, out_dir.c_str());
  const auto start = std::chrono::steady_clock::now();
  // --resume: a stage stages.csv records as ok keeps its results (an interrupted or extended
  // experiment goes on from there); the wall time adds up over the invocations.
  const std::vector<StageOutcome> before =
      options.report_only || options.resume ? finished_stages(plan, out_dir) : std::vector<StageOutcome>{};
  const double wall_before_s = options.resume ? recorded_wall_s(out_dir) : 0.0;
  const std::vector<StageOutcome> outcomes =
      options.report_only ? before : run_stages(plan, program, out_dir, options.jobs, before);
  ReportRun run;
  run.command = std::string("purkinje experiment paper") + (options.quick ? " --quick" : "") + " --jobs " +
                std::to_string(options.jobs) + (options.resume ? " --resume" : "");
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
  paper->add_option("--jobs", options->jobs, "Stages run in parallel (child processes)")->check(CLI::Range(1, 64));
  paper->add_flag("--report-only", options->report_only, "Only rewrite RESULTS.md from the stages already in --out");
  paper->add_flag("--resume", options->resume, "Keep the stages --out records as done; run the others");
  paper->callback([options] { exit_with(experiment_paper(*options)); });
}

}  // namespace purkinje::app
