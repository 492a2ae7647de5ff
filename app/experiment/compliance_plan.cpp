#include "experiment/compliance_plan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <utility>

#include "experiment/stage_builder.hpp"
#include "experiment/task_path.hpp"
#include "purkinje/types/error.hpp"
#include "trial/forward_kinematics.hpp"

namespace purkinje::app {

namespace {

namespace fs = std::filesystem;

constexpr const char* kAxes[3] = {"x", "y", "z"};

// The arm file with the rule's gains at s times the default P.
std::string position_arm_yaml(const TaskConfig& t, const std::vector<RuleGains>& gains, double scale) {
  std::string p = "[", i = "[", d = "[";
  for (std::size_t j = 0; j < gains.size(); ++j) {
    p += (j ? ", " : "") + num(gains[j].gains.p);
    i += (j ? ", " : "") + num(gains[j].gains.i);
    d += (j ? ", " : "") + num(gains[j].gains.d);
  }
  const std::string why = "  # the gain rule at " + num(scale) + " x the default P";
  return edited_arm_yaml(t, {{"  p:", p + "]" + why}, {"  i:", i + "]"}, {"  d:", d + "]"}}, "the gain rule");
}

std::string push_yaml(std::size_t axis, double onset_s, double duration_s, double frequency_hz) {
  std::array<double, 3> f{0.0, 0.0, 0.0};
  f[axis] = kProbeForceN;
  return "type: push, force_n: " + vec(f) + ", start_s: " + num(onset_s) + ", duration_s: " + num(duration_s) +
         ", frequency_hz: " + num(frequency_hz);
}

// A warm-up trial, then per probe the trial without the force and the one with it.
std::uint64_t add_probes(std::vector<Probe>& probes, StageFiles& files, const std::vector<Probe>& wanted,
                         double trial_s) {
  std::uint64_t trial = 1;
  for (Probe p : wanted) {
    p.baseline = trial, p.trial = trial + 1;
    const double duration_s = p.frequency_hz > 0.0 ? trial_s - p.onset_s : kProbeHoldS;
    files.perturbations.emplace_back(Phase{std::string("probe ") + kAxes[p.axis], p.trial, p.trial + 1, ""},
                                     push_yaml(p.axis, p.onset_s, duration_s, p.frequency_hz));
    probes.push_back(p);
    trial += 2;
  }
  return trial;
}

std::vector<Probe> track_probe_set(std::size_t points) {
  std::vector<Probe> out;
  for (std::size_t point = 0; point < points; ++point)
    for (std::size_t axis = 0; axis < 3; ++axis) out.push_back({0, 0, point, axis, kProbeOnsetsS[point], 0.0});
  for (double hz : kDynamicHz)
    for (std::size_t axis = 0; axis < 3; ++axis) out.push_back({0, 0, 0, axis, 0.0, hz});
  return out;
}

// The circle's fastest point blocked by a wall across the path (its free side the one the arm
// comes from), then the unstructured sequence's person in the path and guiding person.
StageFiles contact_files(const TaskPath& path, const ContactTrials& at, double trial_s) {
  const double t_s = path.fastest_time_s(kObstacleLeadS, trial_s - kObstacleAfterS);
  const auto v = path.velocity_m_s(t_s);
  const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const std::array<double, 3> normal{-v[0] / speed, -v[1] / speed, -v[2] / speed};
  StageFiles files;
  files.perturbations.emplace_back(Phase{"obstacle", at.obstacle, at.obstacle + 1, ""},
                                   "type: block, point_m: " + vec(path.at(t_s)) + ", normal: " + vec(normal) +
                                       ", stiffness_n_per_m: " + num(kObstacleStiffnessNPerM) +
                                       ", damping_ns_per_m: " + num(kObstacleDampingNsPerM) +
                                       ", start_s: " + num(t_s - kObstacleLeadS));
  for (const SequenceStep& s : unstructured_steps(path)) {
    if (std::string(s.name) == "person in the path (block)")
      files.perturbations.emplace_back(Phase{s.name, at.block, at.block + 1, ""}, s.yaml);
    if (std::string(s.name) == "person guiding")
      files.perturbations.emplace_back(Phase{s.name, at.guide, at.guide + 1, ""}, s.yaml);
  }
  return files;
}

// The pose of the circle at t_s held: samples_per_trial copies of its joints.
std::string pose_file(const TaskPath& path, double t_s, std::size_t samples) {
  std::ostringstream line;
  line.precision(12);
  const JointVector& q = path.joints_at(t_s);
  for (std::size_t j = 0; j < kArmDof; ++j) line << (j ? " " : "") << q[j];
  std::string text;
  for (std::size_t k = 0; k < samples; ++k) text += line.str() + "\n";
  return text;
}

struct Context {
  PlanBuilder& builder;
  CompliancePlan& out;
  const TaskConfig& circle;
  const TaskConfig& eight;
  const TaskPath& path;
  std::uint64_t mae_trials;
};

void all_telemetry(Stage& s) {
  s.telemetry_trials.clear();
  for (std::uint64_t k = 0; k < s.trials; ++k) s.telemetry_trials.push_back(k);
}

// What a controller runs beside its probes: nothing, its contacts, or its contacts and its own MAE
// stages on the circle (and the eight).
enum class Beside { kNothing, kContact, kContactAndCircle, kContactAndMae };

// The controller's probe, contact and MAE stages; `arm` non-empty: the stage's arm.yaml.
void add_controller_stages(Context& c, ComplianceController& k, const Params& extra, const std::string& arm,
                           const std::string& weights_from, Beside beside) {
  const auto add = [&](const TaskConfig& t, const std::string& name, std::uint64_t trials, StageFiles files) {
    if (!arm.empty()) files.arm_file = (fs::path(c.builder.dir_of(name)) / "arm.yaml").string();
    c.builder.add(t, name, k.controller, trials, files, extra, weights_from, false, "compliance");
    if (!arm.empty()) c.out.plan.stages.back().files.emplace_back("arm.yaml", arm);
    return &c.out.plan.stages.back();
  };
  StageFiles track;
  std::vector<Probe> probes;
  const double trial_s = c.circle.sample_period_s * static_cast<double>(c.circle.samples_per_trial);
  const std::uint64_t n_track = add_probes(probes, track, track_probe_set(c.out.point_times_s.size()), trial_s);
  if (c.out.track_probes.empty()) c.out.track_probes = probes;
  k.track = k.key + "-track";
  all_telemetry(*add(c.circle, k.track, n_track, track));
  for (std::size_t point = 0; point < c.out.point_times_s.size(); ++point) {
    TaskConfig hold = c.circle;
    const std::string name = k.key + "-hold-" + std::to_string(point);
    hold.position_path = (fs::path(c.builder.dir_of(name)) / "pose.txt").string();
    hold.velocity_path.clear();
    StageFiles files;
    std::vector<Probe> hold_probes, wanted;
    for (std::size_t axis = 0; axis < 3; ++axis) wanted.push_back({0, 0, point, axis, kProbeOnsetsS[1], 0.0});
    const std::uint64_t n = add_probes(hold_probes, files, wanted, trial_s);
    if (c.out.hold_probes.size() < 3 * c.out.point_times_s.size())
      c.out.hold_probes.insert(c.out.hold_probes.end(), hold_probes.begin(), hold_probes.end());
    Stage* s = add(hold, name, n, files);
    s->files.emplace_back("pose.txt", pose_file(c.path, c.out.point_times_s[point], c.circle.samples_per_trial));
    all_telemetry(*s);
    k.hold.push_back(name);
  }
  if (beside == Beside::kNothing) return;
  k.contact = k.key + "-contact";
  add(c.circle, k.contact, c.out.contact.guide + 1, contact_files(c.path, c.out.contact, trial_s));
  if (beside == Beside::kContact) return;
  k.circle = k.key + "-circle";
  add(c.circle, k.circle, c.mae_trials, {});
  if (beside == Beside::kContactAndCircle) return;
  k.eight = k.key + "-eight";
  add(c.eight, k.eight, c.mae_trials, {});
}

ComplianceController named(const char* key, const char* label, const char* controller) {
  ComplianceController k;
  k.key = key, k.label = label, k.controller = controller;
  return k;
}

void add_position_controllers(Context& c, bool quick, const std::vector<JointPlant>& plants) {
  const std::vector<double> scales = quick ? std::vector<double>{1.0, 1.0 / 32}
                                           : std::vector<double>{1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125};
  for (double s : scales) {
    ComplianceController k;
    k.key = "position-x" + num(s);
    k.label = s == 1.0 ? "position x1" : "position x1/" + num(1.0 / s);
    k.controller = "position";
    k.gain_scale = s;
    for (std::size_t j = 0; j < plants.size(); ++j)
      k.gains.push_back(design_position_gains(plants[j], s * sim::default_position_gains(plants[j].joint).p));
    add_controller_stages(c, k, {}, position_arm_yaml(c.circle, k.gains, s), "", Beside::kContactAndMae);
    c.out.controllers.push_back(std::move(k));
  }
}

// The payload and the band of the unstructured sequence, one after the other for as many trials
// as there (a tenth in --quick), on the circle from its learnt weights.
StageFiles load_files(const TaskPath& path, bool quick, std::uint64_t& trials) {
  StageFiles files;
  trials = 0;
  for (const SequenceStep& s : unstructured_steps(path)) {
    const std::string name = s.name;
    if (name != "payload 0.5 kg attached" && name != "elastic band attached") continue;
    const std::uint64_t n = quick ? std::max<std::uint64_t>(1, s.trials / 10) : s.trials;
    files.perturbations.emplace_back(Phase{s.name, trials, trials + n, s.yaml}, s.yaml);
    trials += n;
  }
  return files;
}

// The cerebellum learns the circle and the eight (the paper's 500 trials), then the payload and
// the band on the circle; its probes run on frozen weights (`learning: false`): before learning,
// after the circle's, after the loads'. The loads' MAE: frozen, on the bare circle, as the PID's.
void add_cerebellar_controllers(Context& c, bool quick, const CerebellarLearning& reuse) {
  const std::uint64_t n_learn = quick ? 8 : 500;
  std::string circle = reuse.circle, eight = reuse.eight;
  if (circle.empty()) {
    circle = "learn-circle-cerebellar";
    c.builder.add(c.circle, circle, "cerebellar", n_learn, StageFiles{}, Params{}, "", false, "compliance");
  }
  if (eight.empty()) {
    eight = "learn-eight-cerebellar";
    c.builder.add(c.eight, eight, "cerebellar", n_learn, StageFiles{}, Params{}, "", false, "compliance");
  }
  std::uint64_t n_loads = 0;
  StageFiles loads = load_files(c.path, quick, n_loads);
  c.builder.add(c.circle, "learn-loads-cerebellar", "cerebellar", n_loads, std::move(loads), Params{}, circle, false,
                "compliance");
  const Params frozen = {{"learning", "false"}};
  ComplianceController naive = named("cerebellar-naive", "cerebellar before learning", "cerebellar");
  add_controller_stages(c, naive, frozen, "", "", Beside::kNothing);
  c.out.controllers.push_back(std::move(naive));
  ComplianceController learnt = named("cerebellar-learnt", "cerebellar after learning", "cerebellar");
  add_controller_stages(c, learnt, frozen, "", circle, Beside::kContact);
  learnt.circle = circle, learnt.eight = eight;
  c.out.controllers.push_back(std::move(learnt));
  ComplianceController loaded = named("cerebellar-loads", "cerebellar after payload and band", "cerebellar");
  add_controller_stages(c, loaded, frozen, "", "learn-loads-cerebellar", Beside::kContactAndCircle);
  c.out.controllers.push_back(std::move(loaded));
}

}  // namespace

std::vector<JointPlant> rule_joint_plants(const TaskConfig& circle, const TaskConfig& eight) {
  const JointDynamics dynamics = make_joint_dynamics(circle.arm);
  if (!dynamics.inertia_kgm2)
    throw NoSimulatorError("this build has no simulator: the gain rule needs the arm's inertia");
  std::vector<JointPlant> plants(circle.arm.joints.size());
  for (std::size_t j = 0; j < plants.size(); ++j) {
    plants[j].joint = circle.arm.joints[j];
    plants[j].sea = circle.arm.sea[j];
    plants[j].link_damping_nms_per_rad = dynamics.damping_nms_per_rad[j];
    plants[j].link_inertia_min_kgm2 = 1e300;
  }
  for (const TaskConfig* t : {&circle, &eight}) {
    const Trajectory path = make_trajectory(t->position_path, t->velocity_path, t->sample_period_s,
                                            t->samples_per_trial, t->segments, t->arm.joints.size());
    for (std::size_t k = 0; k < path.samples.size(); k += 10) {
      const JointVector m = dynamics.inertia_kgm2(path.samples[k].position_rad);
      for (std::size_t j = 0; j < plants.size(); ++j) {
        plants[j].link_inertia_min_kgm2 = std::min(plants[j].link_inertia_min_kgm2, m[j]);
        plants[j].link_inertia_max_kgm2 = std::max(plants[j].link_inertia_max_kgm2, m[j]);
      }
    }
  }
  return plants;
}

CompliancePlan make_compliance_plan(const std::string& config_dir, const std::string& out_dir, bool quick,
                                    const CerebellarLearning& reuse) {
  CompliancePlan out;
  out.plan.quick = quick;
  const fs::path tasks = fs::path(config_dir) / "tasks";
  const TaskConfig circle = load_task((tasks / "circle.yaml").string());
  const TaskConfig eight = load_task((tasks / "eight.yaml").string());
  out.plan.circle_task_file = circle.file;
  const TaskPath path(circle);
  for (std::size_t p = 0; p < (quick ? 1 : kProbeOnsetsS.size()); ++p)
    out.point_times_s.push_back(kProbeOnsetsS[p] + kProbeSettleS + 0.5 * (kProbeHoldS - kProbeSettleS));
  const double trial_s = circle.sample_period_s * static_cast<double>(circle.samples_per_trial);
  out.obstacle_at_s = path.fastest_time_s(kObstacleLeadS, trial_s - kObstacleAfterS);
  PlanBuilder builder(out.plan, out_dir, quick);
  Context c{builder, out, circle, eight, path, quick ? 3u : 10u};
  add_cerebellar_controllers(c, quick, reuse);  // the longest stages first
  add_position_controllers(c, quick, rule_joint_plants(circle, eight));
  ComplianceController factory = named("factory", "factory", "factory");
  add_controller_stages(c, factory, {}, "", "", Beside::kContactAndMae);
  out.controllers.push_back(std::move(factory));
  return out;
}

}  // namespace purkinje::app
