// Runs the stages of a plan as child `purkinje run` processes (a crash stays in its stage),
// up to `jobs` at once, a stage only after the one it depends on succeeded, with one progress
// bar over all of them on stderr. Off-RT.
#pragma once

#include <signal.h>

#include <optional>
#include <string>
#include <vector>

#include "experiment/plan.hpp"

namespace purkinje::app {

struct StageOutcome {
  std::string name;
  bool ok = false;
  int exit_code = -1;   // the child's; -1 not run or killed
  std::string log;      // <out>/<stage>/run.log
  std::string why;      // empty when ok
  double wall_s = 0.0;
};

// Writes <out>/<stage>/task.yaml (and arm.yaml) and runs `program run task.yaml --out <out>/<stage>`.
// Ctrl-C stops starting stages; the running ones get the signal themselves and stop cleanly.
// A stage `done_before` (in plan order, or empty) records as ok is kept, not run again.
std::vector<StageOutcome> run_stages(const Plan& plan, const std::string& program, const std::string& out_dir, int jobs,
                                     const std::vector<StageOutcome>& done_before = {});

// <dir>/task.yaml, and <dir>/arm.yaml when the stage has its own arm.
void write_stage_files(const Stage& stage, const std::string& dir);
// `purkinje run --telemetry` for the stage: its telemetry trials, or none.
std::string telemetry_argument(const Stage& stage);

// While it lives, Ctrl-C and SIGTERM only ask the experiment to stop (the stages' own
// processes get the signal themselves); the previous handlers come back after.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  bool requested() const;

 private:
  struct sigaction old_int_ {}, old_term_ {}, old_hup_ {};
};

// <stage>/exit_code, a stage's last act ("CODE SECONDS", CODE `not-run` when the stage it starts
// from failed), written atomically by the local runner and by the Slurm batch script; nothing
// when the stage has not ended.
struct StageExitCode {
  std::string code;
  double wall_s = 0.0;
};
std::optional<StageExitCode> read_stage_exit_code(const std::string& stage_dir);

// <out>/stages.csv: each stage's outcome and the experiment's wall time, so --report-only can
// rewrite the report later; finished_stages reads it back (a stage it lacks: the exit_code file
// the stage left in its folder when it ended, else not run).
void save_outcomes(const std::vector<StageOutcome>& outcomes, double wall_s, const std::string& out_dir);
std::vector<StageOutcome> finished_stages(const Plan& plan, const std::string& out_dir);
double recorded_wall_s(const std::string& out_dir);

}  // namespace purkinje::app
