// Runs the stages of a plan on a Slurm cluster: one `sbatch --array` job (a second one, after
// the first, for stages that start from another stage's result), each array task a
// `purkinje run` on its stage folder, which every node must see at the same path. Progress
// and outcomes are read from the stage folders; squeue is asked only every 15 s, to notice a
// task Slurm itself ended. Ctrl-C or SIGTERM cancels the jobs (scancel). sbatch, squeue and
// scancel run as child programs with an argument vector, never through a shell. Off-RT.
#pragma once

#include <string>
#include <vector>

#include "experiment/plan.hpp"
#include "experiment/runner.hpp"
#include "experiment/sweep_file.hpp"

namespace purkinje::app {

// As run_stages: a stage `done_before` records as ok is kept and not submitted again. Throws
// ResourceError when sbatch is missing or refuses the job (its message in the error), and
// ConfigError for an output folder Slurm cannot name (a tab, newline or '%' in it).
std::vector<StageOutcome> run_stages_on_slurm(const Plan& plan, const std::string& program, const std::string& out_dir,
                                              const SlurmResources& resources,
                                              const std::vector<StageOutcome>& done_before = {});

}  // namespace purkinje::app
