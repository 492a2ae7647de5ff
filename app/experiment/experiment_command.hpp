// `purkinje experiment paper`: the experiments of Abadia et al. Sec. III on the simulated arm,
// for the cerebellar controller and the factory position control, each stage a child
// `purkinje run`, then the report (RESULTS.md, results/*.png) from the stages' CSV files.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace purkinje::app {

struct ExperimentOptions {
  std::string out_dir;  // empty: runs/<experiment>-<timestamp>
  bool quick = false;   // few trials and a reduced network: checks the pipeline, not the science
  int jobs = 2;         // stages at once
  bool report_only = false;  // rewrite RESULTS.md from the CSV files already in out_dir
  bool resume = false;       // run only the stages out_dir's stages.csv does not record as ok
};

// Exit 0 when every stage ran and the report was written; 1 when a stage failed (the report
// is still written from what exists); 2 on a configuration error.
int experiment_paper(const ExperimentOptions& options);
// `experiment compliance`: the same, with the compliance plan and report (runs/compliance-<timestamp>).
int experiment_compliance(const ExperimentOptions& options);

// `experiment paper` and `experiment compliance` on the command line.
void add_experiment_commands(CLI::App& app);

}  // namespace purkinje::app
