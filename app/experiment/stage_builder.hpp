// What every stage group of an experiment builds its stages with: the generated task file (the
// task's own settings with absolute paths, the stage's arm file, perturbations and controller
// parameters) and the builder that adds a stage to a plan. Off-RT, at plan time.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "config/task_config.hpp"
#include "experiment/plan.hpp"

namespace purkinje::app {

// A number as YAML takes it back (9 significant digits), and [x, y, z].
std::string num(double x);
std::string vec(const std::array<double, 3>& v);

using Params = std::vector<std::pair<std::string, std::string>>;  // key, YAML value, in order

// A task's own parameters for `controller`, then `extra` (which wins on a repeated key).
Params merged_params(const TaskConfig& task, const std::string& controller, const Params& extra);

struct StageFiles {
  std::string arm_file;          // the arm configuration the stage runs on
  double aligned_delay_s = 0.0;  // the task's unless a delay point changes it
  std::vector<std::pair<Phase, std::string>> perturbations;  // phase, YAML mapping
};

// The task's arm file with its URDF and dynamics paths made absolute and each line that starts
// with a key of `lines` (its indentation included) replaced by key and value; a key the file
// lacks is a ConfigError naming the file and `purpose`.
std::string edited_arm_yaml(const TaskConfig& t, const Params& lines, const std::string& purpose);

// The generated task file: the task's own settings with absolute paths, so it runs from anywhere.
std::string task_yaml(const TaskConfig& t, const std::string& stage_dir, const std::string& controller,
                      std::uint64_t trials, const StageFiles& files, const Params& params);

// Adds the stages of a plan, each with its generated task file.
class PlanBuilder {
 public:
  PlanBuilder(Plan& plan, std::string out_dir, bool quick)
      : plan_(plan),
        out_dir_(std::move(out_dir)),
        quick_(quick),
        // --quick: a reduced network (4 MF per variable = 256 granule cells, 10 cells per side per joint).
        network_(quick ? Params{{"mf_per_variable", "4"}, {"cells_per_side", "10"}} : Params{}),
        density_trials_(quick ? 2 : 20) {}  // the last trials drawn in the path plots

  std::string dir_of(const std::string& stage) const;
  bool quick() const { return quick_; }

  void add(const TaskConfig& t, const std::string& name, const std::string& controller, std::uint64_t trials,
           StageFiles files, Params extra, const std::string& depends_on, bool telemetry, const std::string& task_label);

  // The same three controllers on one task.
  void add_all(const TaskConfig& t, const std::string& stem, std::uint64_t trials, const StageFiles& files,
               const std::string& cerebellar_depends_on, bool telemetry, const std::string& task_label) {
    for (const char* c : {"cerebellar", "factory", "position"})
      add(t, stem + "-" + c, c, trials, files, {}, std::string(c) == "cerebellar" ? cerebellar_depends_on : "",
          telemetry, task_label);
  }

 private:
  // The figures' trials (initial, intermediate, final), the last ones for the path density, in
  // the telemetry; and the DCN raster of the figures' trials for the cerebellum.
  void add_figure_trials(Stage& s, const TaskConfig& t, Params& extra) const;

  Plan& plan_;
  std::string out_dir_;
  bool quick_;
  Params network_;
  std::uint64_t density_trials_;
};

}  // namespace purkinje::app
