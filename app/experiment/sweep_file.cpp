#include "experiment/sweep_file.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "config/number_text.hpp"
#include "config/path_util.hpp"
#include "config/yaml_reader.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::app {

namespace {

constexpr std::int64_t kMaxTrials = 1'000'000;
constexpr std::size_t kMaxStages = 100'000;  // a sweep past this is a typo in a range

std::string label_of(const YAML::Node& v) {
  if (v.IsScalar()) return v.Scalar();
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + v[i].Scalar();
  return s + "]";
}

// `range: {from, to, count}`: count values evenly from `from` to `to`, both included.
std::vector<YAML::Node> range_values(YamlMap& range) {
  const double from = range.number("from", -1e12, 1e12);
  const double to = range.number("to", -1e12, 1e12);
  const auto count = static_cast<std::size_t>(range.integer("count", 1, static_cast<std::int64_t>(kMaxStages)));
  range.reject_unknown_keys();
  std::vector<YAML::Node> out;
  for (std::size_t i = 0; i < count; ++i) {
    // From the ends, not by adding steps: the last value is `to` exactly.
    const double x = count == 1 ? from : from + (to - from) * static_cast<double>(i) / static_cast<double>(count - 1);
    out.push_back(YAML::Load(number_text(x)));
  }
  return out;
}

SweepParameter read_parameter(const YAML::Node& node, const std::string& file, std::size_t index) {
  YamlMap m(node, file, "parameters[" + std::to_string(index) + "]");
  SweepParameter p;
  p.origin = m.origin();
  p.key = m.text("key");
  const std::string expected_key = "a key path of the task (trials.order, controllers.NAME.KEY) or of its arm (arm.sea.stiffness_scale)";
  if (p.key.empty() || p.key.front() == '.' || p.key.back() == '.' || p.key.find("..") != std::string::npos ||
      p.key == "seed" || p.key == "trials.count" || p.key == "controller")
    m.fail(m.node("key"), "key", expected_key + " (seed, trials.count and controller have keys of their own)");
  const bool has_values = m.has("values"), has_range = m.has("range");
  if (has_values == has_range) m.fail(node, "values", "either `values: [...]` or `range: {from, to, count}`");
  if (has_values) {
    const YAML::Node values = m.node("values");
    if (!values.IsSequence() || values.size() == 0)
      m.fail(values, "values", "a non-empty list of values (scalars or lists)");
    for (const YAML::Node& v : values) {
      if (!v.IsScalar() && !v.IsSequence()) m.fail(v, "values", "a list of scalars or lists, not mappings");
      p.values.push_back(YAML::Clone(v));
    }
  } else {
    YamlMap range = m.map("range");
    p.values = range_values(range);
  }
  for (const YAML::Node& v : p.values) p.labels.push_back(label_of(v));
  m.reject_unknown_keys();
  return p;
}

std::vector<std::uint64_t> read_seeds(YamlMap& root) {
  if (!root.has("seeds")) return (root.optional_node("seeds"), std::vector<std::uint64_t>{});
  const YAML::Node node = root.node("seeds");
  const std::string expected = "a list of seeds [1, 2, 3] or {from: S, count: N}";
  std::vector<std::uint64_t> seeds;
  if (node.IsMap()) {
    YamlMap m(node, root.file(), "seeds");
    const auto from = static_cast<std::uint64_t>(m.integer("from", 0, std::int64_t{1} << 52));
    const auto count = static_cast<std::uint64_t>(m.integer("count", 1, static_cast<std::int64_t>(kMaxStages)));
    m.reject_unknown_keys();
    for (std::uint64_t i = 0; i < count; ++i) seeds.push_back(from + i);
    return seeds;
  }
  if (!node.IsSequence() || node.size() == 0) root.fail(node, "seeds", expected);
  std::set<std::uint64_t> seen;
  for (const YAML::Node& s : node) {
    const std::optional<double> x = yaml_as_number(s);
    if (!x || *x < 0 || *x > static_cast<double>(std::int64_t{1} << 53) || static_cast<std::uint64_t>(*x) != *x ||
        !seen.insert(static_cast<std::uint64_t>(*x)).second)
      root.fail(s, "seeds", expected + " of distinct whole numbers >= 0");
    seeds.push_back(static_cast<std::uint64_t>(*x));
  }
  return seeds;
}

void read_slurm(YamlMap& root, SlurmResources& slurm) {
  std::optional<YamlMap> m = root.optional_map("slurm");
  if (!m) return;
  slurm.cpus_per_stage = static_cast<int>(m->integer("cpus_per_stage", slurm.cpus_per_stage, 1, 1024));
  slurm.memory = m->text("memory", "");
  slurm.time_limit = m->text("time", "");
  slurm.max_running = static_cast<int>(m->integer("max_running", 0, 0, 100'000));
  const YAML::Node options = m->optional_node("options");
  if (options.IsDefined() && !options.IsNull()) {
    if (!options.IsSequence()) m->fail(options, "options", "a list of sbatch options, each one argument (--partition=short)");
    for (const YAML::Node& o : options) {
      if (!o.IsScalar() || o.Scalar().rfind("--", 0) != 0)
        m->fail(o, "options", "a list of sbatch long options, each one argument (--partition=short)");
      slurm.options.push_back(o.Scalar());
    }
  }
  m->reject_unknown_keys();
}

// The points a sweep has: the product of the value counts (crossed) or the common count (zipped).
void check_product(const SweepFile& s, YamlMap& root) {
  std::size_t points = s.parameters.empty() ? 1 : (s.zipped ? s.parameters[0].values.size() : 1);
  for (const SweepParameter& p : s.parameters) {
    if (s.zipped && p.values.size() != points)
      throw ConfigError(p.origin + ": parameters: " + p.key + ": expected " + std::to_string(points) +
                        " values like parameters[0] (combine: zip pairs them in order), got " +
                        std::to_string(p.values.size()));
    if (!s.zipped) points *= p.values.size();
    if (points * std::max<std::size_t>(1, s.seeds.size()) > kMaxStages)
      throw ConfigError(root.origin("parameters") + ": parameters: expected at most " + std::to_string(kMaxStages) +
                        " stages (points x seeds), got more");
  }
  std::set<std::string> keys;
  for (const SweepParameter& p : s.parameters)
    if (!keys.insert(p.key).second)
      throw ConfigError(p.origin + ": parameters: " + p.key + ": expected each key once, got it twice");
}

}  // namespace

SweepFile load_sweep(const std::string& path) {
  SweepFile s;
  s.file = path;
  YamlMap root(load_yaml_file(path), path);
  s.task_file = std::filesystem::absolute(resolve_relative_to(path, root.text("task"))).string();
  if (!is_existing_file(s.task_file))
    throw ConfigError(root.origin("task") + ": task: expected an existing task file, got '" + s.task_file + "'");
  s.controller = root.text("controller", "");
  s.trials = static_cast<std::uint64_t>(root.integer("trials", 1, kMaxTrials));
  s.final_window_trials = static_cast<std::uint64_t>(
      root.integer("final_window_trials", static_cast<std::int64_t>((s.trials + 4) / 5), 1, static_cast<std::int64_t>(s.trials)));
  s.seeds = read_seeds(root);
  s.zipped = root.choice("combine", {"cross", "zip"}, "cross") == "zip";
  const YAML::Node parameters = root.optional_node("parameters");
  if (parameters.IsDefined() && !parameters.IsNull()) {
    if (!parameters.IsSequence()) root.fail(parameters, "parameters", "a list of {key: PATH, values: [...] | range: {...}}");
    for (std::size_t i = 0; i < parameters.size(); ++i) s.parameters.push_back(read_parameter(parameters[i], path, i));
  }
  read_slurm(root, s.slurm);
  root.reject_unknown_keys();
  check_product(s, root);
  return s;
}

}  // namespace purkinje::app
