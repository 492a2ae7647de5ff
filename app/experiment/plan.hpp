// The stages of `experiment paper` and the task file each one runs: the paper's tasks for both
// controllers, the unstructured sequence on the learnt circle, the unseen trajectory, the
// sensitivity points and the compliance stage group. Off-RT, before any stage starts.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "config/task_config.hpp"

namespace purkinje::app {

// A window of trials [first, last), as the paper's tables average them.
struct TrialWindow {
  std::string label;  // initial, middle, final
  std::uint64_t first = 0, last = 0;
};

// One phase of the unstructured sequence, by trial [first, last).
struct Phase {
  std::string name;
  std::uint64_t first = 0, last = 0;
  std::string perturbation_yaml;  // a flow mapping without `trials`, empty: none
};

struct Stage {
  std::string name;        // folder under the output folder: circle-cerebellar ...
  std::string task;        // circle, eight, target_reaching, unseen, unstructured, sensitivity
  std::string controller;  // cerebellar | position
  std::uint64_t trials = 0;
  std::string depends_on;  // the stage whose learnt weights this one starts from; empty: none
  std::vector<std::uint64_t> telemetry_trials;
  std::vector<std::uint64_t> figure_trials;  // initial, intermediate, final (Figs. 4-6); empty: none
  std::uint64_t density_from = 0;            // the path plots draw trials [density_from, trials)
  std::string task_yaml;   // the generated task file's text
  // Written into the stage's folder before it runs, name and text (arm.yaml, a pose), which the task names.
  std::vector<std::pair<std::string, std::string>> files;
  std::string sensitivity; // sensitivity point label (stiffness 0.5x, delay 20 ms ...); empty: none
};

struct CompliancePlan;

struct Plan {
  bool quick = false;
  std::vector<Stage> stages;
  std::vector<Phase> phases;  // the unstructured sequence
  std::uint64_t final_window_trials = 0;  // sensitivity: the final MAE is the mean of these last trials
  std::uint64_t sensitivity_trials = 0;
  std::string circle_task_file;           // for the path plots' kinematics
  // The compliance stage group (`experiment paper`), its stages among `stages`; null: none.
  std::shared_ptr<const CompliancePlan> compliance;
  // The paper's windows for a task of `trials` (Tables III / IV), scaled in quick mode.
  static std::vector<TrialWindow> windows(const std::string& task, std::uint64_t trials);
  const Stage* find(const std::string& name) const;
};

class TaskPath;

// One step of Fig. 7's sequence on the circle: its perturbation a YAML flow mapping without
// `trials` (empty: none).
struct SequenceStep {
  const char* name;
  std::uint64_t trials;
  std::string yaml;
};
std::vector<SequenceStep> unstructured_steps(const TaskPath& path);

// Throws ConfigError naming the task file on bad input.
Plan make_plan(const std::string& config_dir, const std::string& out_dir, bool quick);

}  // namespace purkinje::app
