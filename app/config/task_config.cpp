#include "config/task_config.hpp"

#include <filesystem>

#include "config/arm_config_file.hpp"
#include "config/path_util.hpp"
#include "config/yaml_reader.hpp"

namespace purkinje::app {

namespace {

constexpr double kMaxForceN = 1e3;
constexpr double kMaxLengthM = 10.0;
constexpr std::uint64_t kMaxTrials = 1'000'000;

std::array<double, 3> vec3(YamlMap& m, const std::string& key, double lo, double hi) {
  const std::vector<double> v = m.numbers(key, 3, lo, hi);
  return {v[0], v[1], v[2]};
}

std::array<double, 3> vec3(YamlMap& m, const std::string& key, std::array<double, 3> fallback, double lo, double hi) {
  return m.has(key) ? vec3(m, key, lo, hi) : (m.optional_node(key), fallback);
}

ScheduledPerturbation read_perturbation(const YAML::Node& node, const std::string& file, std::size_t index) {
  YamlMap m(node, file, "perturbations[" + std::to_string(index) + "]");
  ScheduledPerturbation p;
  p.origin = m.origin();
  const std::vector<std::string> types = {"payload", "elastic_band", "push", "block", "guide"};
  if (!m.has("type")) m.fail(YAML::Node(), "type", "one of payload, elastic_band, push, block, guide");
  const std::string type = m.choice("type", types, "");
  const std::vector<double> range = m.numbers("trials", 2, 0.0, static_cast<double>(kMaxTrials));
  if (range[0] > range[1] || range[0] != static_cast<std::uint64_t>(range[0]) ||
      range[1] != static_cast<std::uint64_t>(range[1]))
    m.fail(m.node("trials"), "trials", "[first, last] whole trial numbers with first <= last");
  p.trials = {static_cast<std::uint64_t>(range[0]), static_cast<std::uint64_t>(range[1])};
  if (type == "payload") {
    sim::Payload x;
    x.mass_kg = m.number("mass_kg", x.mass_kg, 0.0, 20.0);
    x.rod_length_m = m.number("rod_length_m", x.rod_length_m, 0.01, kMaxLengthM);
    p.what = x;
  } else if (type == "elastic_band") {
    sim::ElasticBand x;
    x.anchor_m = vec3(m, "anchor_m", -kMaxLengthM, kMaxLengthM);
    x.stiffness_n_per_m = m.number("stiffness_n_per_m", x.stiffness_n_per_m, 0.0, 1e5);
    x.rest_length_m = m.number("rest_length_m", x.rest_length_m, 0.0, kMaxLengthM);
    p.what = x;
  } else if (type == "push") {
    sim::Push x;
    x.force_n = vec3(m, "force_n", -kMaxForceN, kMaxForceN);
    x.start_s = m.number("start_s", x.start_s, 0.0, 1e3);
    x.duration_s = m.number("duration_s", x.duration_s, 0.0, 1e3);
    // Up to 100 Hz: a quarter of the 2 ms loop's Nyquist rate, far past the arm's modes of interest.
    x.frequency_hz = m.number("frequency_hz", x.frequency_hz, 0.0, 100.0);
    p.what = x;
  } else if (type == "guide") {
    sim::Guide x;
    x.from_m = vec3(m, "from_m", -kMaxLengthM, kMaxLengthM);
    x.to_m = vec3(m, "to_m", -kMaxLengthM, kMaxLengthM);
    x.start_s = m.number("start_s", x.start_s, 0.0, 1e3);
    x.duration_s = m.number("duration_s", x.duration_s, 0.0, 1e3);
    x.stiffness_n_per_m = m.number("stiffness_n_per_m", x.stiffness_n_per_m, 0.0, 1e5);
    x.damping_ns_per_m = m.number("damping_ns_per_m", x.damping_ns_per_m, 0.0, 1e4);
    p.what = x;
  } else {
    sim::Block x;
    x.point_m = vec3(m, "point_m", -kMaxLengthM, kMaxLengthM);
    x.normal = vec3(m, "normal", x.normal, -1.0, 1.0);
    const double n2 = x.normal[0] * x.normal[0] + x.normal[1] * x.normal[1] + x.normal[2] * x.normal[2];
    if (n2 < 1e-12) m.fail(m.node("normal"), "normal", "a non-zero direction [x, y, z]");
    x.stiffness_n_per_m = m.number("stiffness_n_per_m", x.stiffness_n_per_m, 0.0, 1e7);
    x.damping_ns_per_m = m.number("damping_ns_per_m", x.damping_ns_per_m, 0.0, 1e5);
    x.start_s = m.number("start_s", x.start_s, 0.0, 1e3);
    p.what = x;
  }
  m.reject_unknown_keys();
  return p;
}

ScheduledSwitch read_switch(const YAML::Node& node, const std::string& file, std::size_t index) {
  YamlMap m(node, file, "switches[" + std::to_string(index) + "]");
  ScheduledSwitch s;
  s.origin = m.origin();
  s.trial = static_cast<std::uint64_t>(m.integer("trial", 0, static_cast<std::int64_t>(kMaxTrials)));
  s.controller = m.text("controller");
  m.reject_unknown_keys();
  return s;
}

ParameterSet read_parameters(const YAML::Node& node, const std::string& file, const std::string& context,
                             std::vector<std::pair<std::string, ParameterSet::Value>>& record) {
  ParameterSet set(context);
  if (!node.IsDefined() || node.IsNull()) return set;
  if (!node.IsMap())
    throw ConfigError(yaml_origin(file, node) + ": " + context + ": expected a mapping of parameter: value, got " +
                      yaml_describe(node));
  const std::string expected = "a number, a list of numbers, a string or true/false";
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    ParameterSet::Value value;
    value.origin = yaml_origin(file, v);
    const auto bad = [&] {
      throw ConfigError(value.origin + ": " + context + "." + key + ": expected " + expected + ", got " +
                        yaml_describe(v));
    };
    if (v.IsSequence()) {
      for (const YAML::Node& item : v) {
        const std::optional<double> x = yaml_as_number(item);
        if (!x) bad();
        value.numbers.push_back(*x);
      }
      if (value.numbers.empty()) bad();
    } else if (!v.IsScalar()) {
      bad();
    } else if (const std::optional<double> x = yaml_as_number(v)) {
      value.numbers = {*x};
    } else if (const std::optional<bool> b = yaml_as_flag(v)) {
      value.kind = ParameterSet::Kind::kFlag;
      value.flag = *b;
    } else {
      value.kind = ParameterSet::Kind::kText;
      value.text = v.Scalar();
    }
    switch (value.kind) {
      case ParameterSet::Kind::kNumbers: set.set_numbers(key, value.numbers, value.origin); break;
      case ParameterSet::Kind::kFlag: set.set_flag(key, value.flag, value.origin); break;
      case ParameterSet::Kind::kText: set.set_text(key, value.text, value.origin); break;
    }
    record.emplace_back(key, std::move(value));
  }
  return set;
}

}  // namespace

const char* to_string(TrialOrder order) {
  return order == TrialOrder::kSequential ? "sequential" : "random_segment";
}

TrialPerturbations TaskConfig::perturbations_for(std::uint64_t trial) const {
  TrialPerturbations out;
  for (const ScheduledPerturbation& p : perturbations) {
    if (!p.trials.contains(trial)) continue;
    if (const auto* x = std::get_if<sim::Payload>(&p.what)) out.payload = *x;
    if (const auto* x = std::get_if<sim::ElasticBand>(&p.what)) out.elastic_band = *x;
    if (const auto* x = std::get_if<sim::Push>(&p.what)) out.push = *x;
    if (const auto* x = std::get_if<sim::Block>(&p.what)) out.block = *x;
    if (const auto* x = std::get_if<sim::Guide>(&p.what)) out.guide = *x;
  }
  return out;
}

ParameterSet TaskConfig::parameters_for(const std::string& controller_name) const {
  auto it = controllers.find(controller_name);
  return it == controllers.end() ? ParameterSet("controllers." + controller_name) : it->second;
}

const ScheduledSwitch* TaskConfig::switch_at(std::uint64_t trial) const {
  for (const ScheduledSwitch& s : switches)
    if (s.trial == trial) return &s;
  return nullptr;
}

namespace {

void read_trajectory(YamlMap& root, const std::string& path, TaskConfig& task) {
  YamlMap traj = root.map("trajectory");
  task.position_path = resolve_relative_to(path, traj.text("position"));
  if (traj.has("velocity")) task.velocity_path = resolve_relative_to(path, traj.text("velocity"));
  else traj.optional_node("velocity");
  task.sample_period_s = traj.number("sample_period_s", 1e-4, 0.1);
  task.samples_per_trial = static_cast<std::size_t>(traj.integer("samples_per_trial", 2, 1'000'000));
  traj.reject_unknown_keys();
}

void read_trials(YamlMap& root, TaskConfig& task) {
  YamlMap trials = root.map("trials");
  task.trials = static_cast<std::uint64_t>(trials.integer("count", 1, kMaxTrials));
  task.order = trials.choice("order", {"sequential", "random_segment"}, "sequential") == "sequential"
                   ? TrialOrder::kSequential
                   : TrialOrder::kRandomSegment;
  task.segments = static_cast<std::size_t>(trials.integer("segments", 1, 1, 10'000));
  trials.reject_unknown_keys();
}

void read_perturbations(YamlMap& root, const std::string& path, TaskConfig& task) {
  const YAML::Node perturbations = root.optional_node("perturbations");
  if (!perturbations.IsDefined() || perturbations.IsNull()) return;
  if (!perturbations.IsSequence())
    root.fail(perturbations, "perturbations", "a list of {type, trials: [first, last], ...}");
  for (std::size_t i = 0; i < perturbations.size(); ++i)
    task.perturbations.push_back(read_perturbation(perturbations[i], path, i));
}

void read_switches(YamlMap& root, const std::string& path, TaskConfig& task) {
  const YAML::Node switches = root.optional_node("switches");
  if (!switches.IsDefined() || switches.IsNull()) return;
  const std::string expected = "a list of {trial: N, controller: NAME} with ascending trials";
  if (!switches.IsSequence()) root.fail(switches, "switches", expected);
  for (std::size_t i = 0; i < switches.size(); ++i) {
    task.switches.push_back(read_switch(switches[i], path, i));
    if (i > 0 && task.switches[i].trial <= task.switches[i - 1].trial)
      throw ConfigError(task.switches[i].origin + ": switches[" + std::to_string(i) + "].trial: expected " +
                        expected + " (trial " + std::to_string(task.switches[i].trial) + " follows trial " +
                        std::to_string(task.switches[i - 1].trial) + ")");
  }
}

// `loop:` (the command guard, the overrun fault) and `checkpoint:`.
void read_loop_and_checkpoint(YamlMap& root, TaskConfig& task) {
  // Why 1000 N m/s by default: libfranka's bound, 2 N m per 2 ms tick, is 4 % of Baxter's
  // 50 N m shoulder limit, so a switch cannot jolt the arm, while the cerebellum's torque (a
  // 15-step mean of DCN spike counts) moves far less per tick when it tracks (see config/README.md).
  if (std::optional<YamlMap> loop = root.optional_map("loop")) {
    task.max_torque_rate_nm_s = loop->number("max_torque_rate_nm_s", task.max_torque_rate_nm_s, 0.0, 1e6);
    task.overrun_fault_ticks = static_cast<std::uint32_t>(
        loop->integer("overrun_fault_ticks", task.overrun_fault_ticks, 0, 1'000'000));
    loop->reject_unknown_keys();
  }
  // Every 100 trials by default (task_config.hpp says why): a crash loses at most 100 trials.
  if (std::optional<YamlMap> checkpoint = root.optional_map("checkpoint")) {
    task.checkpoint_every_trials = static_cast<std::uint64_t>(checkpoint->integer(
        "every_trials", static_cast<std::int64_t>(task.checkpoint_every_trials), 0, static_cast<std::int64_t>(kMaxTrials)));
    checkpoint->reject_unknown_keys();
  }
}

void read_controllers(YamlMap& root, TaskConfig& task) {
  task.controller = root.text("controller");
  // `none` says so explicitly: a faulting controller then stops the run.
  task.fallback_origin = root.origin("fallback");
  task.fallback_given = root.has("fallback");
  task.fallback = root.text("fallback", task.fallback);
  if (task.fallback == "none") task.fallback.clear();
}

void read_controller_parameters(YamlMap& root, const std::string& path, TaskConfig& task) {
  const YAML::Node controllers = root.optional_node("controllers");
  if (!controllers.IsDefined() || controllers.IsNull()) return;
  if (!controllers.IsMap()) root.fail(controllers, "controllers", "a mapping of controller name: {parameters}");
  for (const auto& kv : controllers) {
    const std::string name = kv.first.Scalar();
    task.controller_origins.emplace(name, yaml_origin(path, kv.first));
    task.controllers.emplace(name, read_parameters(kv.second, path, "controllers." + name, task.controller_values[name]));
  }
}

}  // namespace

TaskConfig load_task(const std::string& path) {
  TaskConfig task;
  task.file = path;
  YamlMap root(load_yaml_file(path), path);
  const bool named = root.has("name");
  task.name = root.text("name", std::filesystem::path(path).stem().string());
  if (!is_safe_name(task.name))
    throw ConfigError((named ? root.origin("name") : path) + ": name: expected " + kSafeNameForm + ", got '" +
                      task.name + "'" + (named ? "" : " (the file's name, used when the task gives no name:)") +
                      ": it names trials.csv's rows and the runs/ folder");
  task.arm_file = resolve_relative_to(path, root.text("arm"));
  if (!is_existing_file(task.arm_file))
    throw ConfigError(root.origin("arm") + ": arm: expected an existing arm configuration file, got '" +
                      task.arm_file + "'");
  read_trajectory(root, path, task);
  read_trials(root, task);
  task.seed = static_cast<std::uint64_t>(root.integer("seed", 1234, 0, kMaxSeed));
  if (std::optional<YamlMap> metrics = root.optional_map("metrics")) {
    task.aligned_delay_s = metrics->number("aligned_delay_s", task.aligned_delay_s, 0.0, 1.0);
    metrics->reject_unknown_keys();
  }
  read_perturbations(root, path, task);
  // Where the simulated arm writes each trial's block / push / guide forces (absent: nowhere).
  std::string interaction_forces_csv;
  if (root.has("interaction_forces_csv")) interaction_forces_csv = resolve_relative_to(path, root.text("interaction_forces_csv"));
  else root.optional_node("interaction_forces_csv");
  read_controllers(root, task);
  read_switches(root, path, task);
  read_loop_and_checkpoint(root, task);
  read_controller_parameters(root, path, task);
  root.reject_unknown_keys();

  task.arm = load_arm_config(task.arm_file);
  task.arm.control_period_s = task.sample_period_s;
  task.arm.interaction_forces_csv = interaction_forces_csv;
  return task;
}

}  // namespace purkinje::app
