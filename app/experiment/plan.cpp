#include "experiment/plan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <utility>

#include "purkinje/types/error.hpp"
#include "experiment/compliance_plan.hpp"
#include "experiment/stage_builder.hpp"
#include "experiment/task_path.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

// The arm file with every spring `scale` times as stiff.
std::string scaled_arm_yaml(const TaskConfig& t, double scale) {
  std::string springs = "[";
  for (std::size_t j = 0; j < t.arm.sea.size(); ++j) springs += (j ? ", " : "") + num(scale * t.arm.sea[j].stiffness_nm_per_rad);
  return edited_arm_yaml(t, {{"  stiffness_nm_per_rad:", springs + "]  # " + num(scale) + " x the default"}},
                         "the stiffness sensitivity");
}

}  // namespace

std::vector<TrialWindow> Plan::windows(const std::string& task, std::uint64_t trials) {
  // Table III (circle, eight): trials 0-100 / 100-200 / 400-500 of 500; Table IV (target
  // reaching): 0-100 / 300-400 / 900-1000 of 1000. As fractions, so --quick keeps the layout.
  const bool reaching = task == "target_reaching";
  const std::array<std::array<double, 2>, 3> f =
      reaching ? std::array<std::array<double, 2>, 3>{{{0.0, 0.1}, {0.3, 0.4}, {0.9, 1.0}}}
               : std::array<std::array<double, 2>, 3>{{{0.0, 0.2}, {0.2, 0.4}, {0.8, 1.0}}};
  const std::array<const char*, 3> labels = {"initial", "middle", "final"};
  std::vector<TrialWindow> out;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto n = static_cast<double>(trials);
    std::uint64_t first = static_cast<std::uint64_t>(std::llround(f[i][0] * n));
    std::uint64_t last = static_cast<std::uint64_t>(std::llround(f[i][1] * n));
    first = std::min(first, trials - 1);
    last = std::clamp(last, first + 1, trials);
    out.push_back({labels[i], first, last});
  }
  return out;
}

const Stage* Plan::find(const std::string& name) const {
  for (const Stage& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

// Fig. 7's sequence. The band is tied 0.3 m below the circle's centre (a table); the push is one
// finger's 5 N, outward, for 0.3 s; the guide's hand leads the end effector along the chord from
// its desired point at 0.5 s to the one at 1.5 s; the person stands 25 mm inside the circle at 1 s.
std::vector<SequenceStep> unstructured_steps(const TaskPath& path) {
  const std::array<double, 3>& c = path.centre();
  const std::array<double, 3> band_anchor{c[0], c[1], c[2] - 0.3};
  const auto p1 = path.at(1.0);
  const auto u1 = path.outward(1.0);
  const std::array<double, 3> wall{p1[0] - 0.025 * u1[0], p1[1] - 0.025 * u1[1], p1[2]};
  return {
      {"learnt circle", 20, ""},
      {"payload 0.5 kg attached", 60, "type: payload, mass_kg: 0.5, rod_length_m: 0.3"},
      {"payload detached", 40, ""},
      {"elastic band attached", 60, "type: elastic_band, anchor_m: " + vec(band_anchor) + ", stiffness_n_per_m: 50, rest_length_m: 0.1"},
      {"elastic band detached", 40, ""},
      {"one-finger push", 10, "type: push, force_n: " + vec(path.outward(0.5, 5.0)) + ", start_s: 0.5, duration_s: 0.3"},
      {"free", 10, ""},
      {"person guiding", 10, "type: guide, from_m: " + vec(path.at(0.5)) + ", to_m: " + vec(path.at(1.5)) +
                                 ", start_s: 0.5, duration_s: 1.0, stiffness_n_per_m: 200, damping_ns_per_m: 10"},
      {"free", 10, ""},
      {"person in the path (block)", 10, "type: block, point_m: " + vec(wall) + ", normal: " + vec(path.outward(1.0, -1.0)) +
                                             ", stiffness_n_per_m: 5000, damping_ns_per_m: 50"},
      {"free", 30, ""},
  };
}

namespace {

// The phases of the sequence into plan.phases, their perturbations into the stage files;
// returns the sequence's trials.
std::uint64_t add_unstructured_phases(Plan& plan, const TaskConfig& circle, StageFiles& sequence) {
  std::uint64_t trial = 0;
  for (const SequenceStep& s : unstructured_steps(TaskPath(circle))) {
    const std::uint64_t n = plan.quick ? std::max<std::uint64_t>(1, s.trials / 10) : s.trials;
    Phase p{s.name, trial, trial + n, s.yaml};
    plan.phases.push_back(p);
    if (!s.yaml.empty()) sequence.perturbations.emplace_back(p, s.yaml);
    trial += n;
  }
  return trial;
}

// Sensitivity on the circle, fewer trials per point; 1x and 50 ms are the circle stages.
void add_sensitivity(PlanBuilder& b, Plan& plan, const TaskConfig& circle) {
  plan.sensitivity_trials = plan.quick ? 6 : 300;
  plan.final_window_trials = plan.quick ? 2 : 50;
  const auto point = [&](const std::string& name, const std::string& label, const char* controller, StageFiles files,
                         Params extra) {
    b.add(circle, name, controller, plan.sensitivity_trials, std::move(files), std::move(extra), "", false, "sensitivity");
    plan.stages.back().sensitivity = label;
  };
  for (double scale : {0.5, 2.0}) {
    for (const char* c : {"cerebellar", "factory", "position"}) {
      const std::string name = "stiffness-" + num(scale) + "x-" + c;
      StageFiles files;
      files.arm_file = (fs::path(b.dir_of(name)) / "arm.yaml").string();
      point(name, "stiffness " + num(scale) + "x", c, files, {});
      plan.stages.back().files.emplace_back("arm.yaml", scaled_arm_yaml(circle, scale));
    }
  }
  for (double delay_s : {0.02, 0.1}) {
    StageFiles files;
    files.aligned_delay_s = delay_s;
    const std::string ms = num(delay_s * 1e3);
    point("delay-" + ms + "ms-cerebellar", "delay " + ms + " ms", "cerebellar", files,
          {{"afferent_delay_s", num(delay_s)}, {"efferent_delay_s", num(delay_s)}});
  }
}

}  // namespace

Plan make_plan(const std::string& config_dir, const std::string& out_dir, bool quick) {
  Plan plan;
  plan.quick = quick;
  const fs::path tasks = fs::path(config_dir) / "tasks";
  PlanBuilder b(plan, out_dir, quick);
  const TaskConfig circle = load_task((tasks / "circle.yaml").string());
  const TaskConfig eight = load_task((tasks / "eight.yaml").string());
  const TaskConfig reaching = load_task((tasks / "target_reaching.yaml").string());
  const TaskConfig unseen = load_task((tasks / "unseen.yaml").string());
  plan.circle_task_file = circle.file;

  // The paper's learning tasks; target reaching first: the longest stage starts first.
  const std::uint64_t n_learn = quick ? 8 : 500, n_reach = quick ? 16 : 1000;
  b.add_all(reaching, "target_reaching", n_reach, {}, "", true, "target_reaching");
  b.add_all(circle, "circle", n_learn, {}, "", true, "circle");
  // The unstructured sequence on the learnt circle (Fig. 7).
  StageFiles sequence;
  const std::uint64_t sequence_trials = add_unstructured_phases(plan, circle, sequence);
  b.add_all(circle, "unstructured", sequence_trials, sequence, "circle-cerebellar", false, "unstructured");
  b.add_all(eight, "eight", n_learn, {}, "", true, "eight");
  b.add_all(unseen, "unseen", n_learn, {}, "", true, "unseen");
  add_sensitivity(b, plan, circle);
  // Compliance, its learnt cerebellum the circle's and the eight's stages above.
  auto compliance = std::make_shared<CompliancePlan>(
      make_compliance_plan(config_dir, out_dir, quick, {"circle-cerebellar", "eight-cerebellar"}));
  plan.stages.insert(plan.stages.end(), compliance->plan.stages.begin(), compliance->plan.stages.end());
  plan.compliance = std::move(compliance);
  return plan;
}

}  // namespace purkinje::app
