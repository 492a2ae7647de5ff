// `purkinje experiment paper` (Abadia et al. Sec. III on the simulated arm, the cerebellar
// controller beside the factory position control) and `experiment compliance`: each stage a
// child `purkinje run` on the chosen executor, then the report from the stages' CSV files.
#pragma once

#include <string>
#include <vector>

#include "experiment/runner.hpp"
#include "experiment/sweep_file.hpp"

namespace CLI {
class App;
}

namespace purkinje::app {

// Where the stages run: child processes here (`jobs` at a time) or a Slurm job array.
struct ExecutorOptions {
  std::string executor = "local";  // local | slurm
  int jobs = 2;
  SlurmResources slurm;            // the command line's, over the sweep file's
  int cpus_per_stage = 0;          // 0: the sweep file's (default 1)
  std::string memory, time_limit;  // empty: the sweep file's
  std::vector<std::string> sbatch_options;  // after the sweep file's
};

// Runs the plan's stages on the executor; a stage `done_before` records as ok is kept.
std::vector<StageOutcome> execute_stages(const Plan& plan, const std::string& out_dir, const ExecutorOptions& executor,
                                         const std::vector<StageOutcome>& done_before);

// "2 at a time" / "as a Slurm job array"; the flags that chose it, for the record.
std::string executor_label(const ExecutorOptions& executor);
std::string executor_flags(const ExecutorOptions& executor);
// --jobs, --executor and the Slurm resources, on `paper`, `compliance` and `sweep`.
void add_executor_options(CLI::App& command, ExecutorOptions& executor);

struct ExperimentOptions {
  std::string out_dir;  // empty: runs/<experiment>-<timestamp>
  bool quick = false;   // few trials and a reduced network: checks the pipeline, not the science
  ExecutorOptions executor;
  bool report_only = false;  // rewrite RESULTS.md from the CSV files already in out_dir
  bool resume = false;       // run only the stages out_dir's stages.csv does not record as ok
};

// Exit 0 when every stage ran and the report was written; 1 when a stage failed (the report
// is still written from what exists); 2 on a configuration error.
int experiment_paper(const ExperimentOptions& options);
// `experiment compliance`: the same, with the compliance plan and report (runs/compliance-<timestamp>).
int experiment_compliance(const ExperimentOptions& options);

// `experiment paper`, `experiment compliance` and `experiment sweep` on the command line.
void add_experiment_commands(CLI::App& app);

}  // namespace purkinje::app
