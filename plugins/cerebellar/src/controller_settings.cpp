#include "purkinje/cerebellar/controller_settings.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace purkinje::cerebellar {
namespace {

constexpr double kBig = 1e9;
// At most 2^28 PF-PC synapses (1 GiB of float weights, 7.5x the paper's 36 M): every checkpoint
// writes, syncs and hashes the whole matrix (144 MB take ~1.6 s), and a controller board's
// 2-4 GB must also hold the arm and the run.
constexpr std::size_t kMaxSynapses = std::size_t{1} << 28;

// The rule's factors (README, "Scales from the arm"): the paper's values on Baxter's s0..e1 (50 N m).
constexpr double kErrorKpPerRad = 2.0;      // the paper's kp, 1.5-3 per rad
constexpr double kErrorKvPerRadPerS = 1.0;  // the paper's kv, 0.5-3 per rad/s
constexpr double kBrakeKpPerRad = 0.4;      // 20 N m/rad on a 50 N m joint
constexpr double kBrakeKdSPerRad = 0.1;     // 5 N m s/rad on a 50 N m joint

std::vector<double> scaled(std::vector<double> v, double factor) {
  for (double& x : v) x *= factor;
  return v;
}

[[noreturn]] void fail(const ParameterSet& p, const std::string& key, const std::string& what) {
  throw ParameterError((p.context().empty() ? "" : p.context() + ".") + key + ": " + what);
}

// `learned_joints`: the arm's joints by name, blank- or comma-separated; default every joint.
std::vector<std::size_t> learned_joints(const ControllerConfig& config) {
  const ParameterSet& p = config.params;
  std::vector<std::size_t> out;
  if (!p.has("learned_joints")) {
    for (std::size_t j = 0; j < config.dof; ++j) out.push_back(j);
    return out;
  }
  std::string names = p.text("learned_joints", "");
  std::replace(names.begin(), names.end(), ',', ' ');
  std::istringstream words(names);
  std::string known;
  for (std::size_t j = 0; j < config.joint_names.size(); ++j) known += (j ? " " : "") + config.joint_names[j];
  for (std::string name; words >> name;) {
    const auto it = std::find(config.joint_names.begin(), config.joint_names.end(), name);
    const auto j = static_cast<std::size_t>(it - config.joint_names.begin());
    if (it == config.joint_names.end() || j >= config.dof)
      fail(p, "learned_joints", "expected joints of the arm (" + known + "), got '" + name + "'");
    if (std::find(out.begin(), out.end(), j) != out.end())
      fail(p, "learned_joints", "expected each joint once, got '" + name + "' twice");
    out.push_back(j);
  }
  if (out.empty()) fail(p, "learned_joints", "expected at least one joint of the arm (" + known + ")");
  return out;
}

// Whole control periods in a delay.
std::size_t delay_steps(const ParameterSet& p, const std::string& key, double fallback_s, double period_s) {
  const double delay_s = p.number(key, fallback_s, 0.0, 10.0);
  const double n = delay_s / period_s;
  if (std::abs(n - std::round(n)) > 1e-6)
    fail(p, key, "expected a whole number of control periods (" + std::to_string(period_s) + " s), got " +
                     std::to_string(delay_s) + " s");
  return static_cast<std::size_t>(std::lround(n));
}

LifParams read_cell(const ParameterSet& p, const std::string& prefix, const LifParams& d) {
  LifParams c;
  c.c_pf = p.number(prefix + "_c_pf", d.c_pf, 1e-6, kBig);
  c.gl_ns = p.number(prefix + "_gl_ns", d.gl_ns, 1e-9, kBig);
  c.el_mv = p.number(prefix + "_el_mv", d.el_mv, -200.0, 100.0);
  c.vthr_mv = p.number(prefix + "_vthr_mv", d.vthr_mv, -200.0, 100.0);
  c.e_exc_mv = p.number(prefix + "_e_exc_mv", d.e_exc_mv, -200.0, 100.0);
  c.e_inh_mv = p.number(prefix + "_e_inh_mv", d.e_inh_mv, -200.0, 100.0);
  c.tau_ampa_ms = p.number(prefix + "_tau_ampa_ms", d.tau_ampa_ms, 1e-6, kBig);
  c.tau_nmda_ms = p.number(prefix + "_tau_nmda_ms", d.tau_nmda_ms, 0.0, kBig);
  c.tau_gaba_ms = p.number(prefix + "_tau_gaba_ms", d.tau_gaba_ms, 0.0, kBig);
  c.refractory_ms = p.number(prefix + "_refractory_ms", d.refractory_ms, 0.0, kBig);
  if (!(c.vthr_mv > c.el_mv)) fail(p, prefix + "_vthr_mv", "expected a threshold above the resting potential");
  return c;
}

// A range of the envelope; a joint the trajectory does not move gets `min_span` around it.
FieldRange envelope_range(double lo, double hi, double min_span) {
  if (hi - lo >= min_span) return {lo, hi};
  const double mid = 0.5 * (lo + hi);
  return {mid - 0.5 * min_span, mid + 0.5 * min_span};
}

std::vector<FieldRange> ranges(const ParameterSet& p, const std::string& key_min, const std::string& key_max,
                               const std::vector<FieldRange>& fallback) {
  const std::size_t n = fallback.size();
  std::vector<double> lo(n), hi(n);
  for (std::size_t j = 0; j < n; ++j) {
    lo[j] = fallback[j].min;
    hi[j] = fallback[j].max;
  }
  lo = p.numbers(key_min, n, lo, -kBig, kBig);
  hi = p.numbers(key_max, n, hi, -kBig, kBig);
  std::vector<FieldRange> out(n);
  for (std::size_t j = 0; j < n; ++j) {
    if (!(lo[j] < hi[j]))
      fail(p, key_min, "expected " + key_min + "[" + std::to_string(j) + "] < " + key_max + "[" +
                           std::to_string(j) + "], got " + std::to_string(lo[j]) + " and " + std::to_string(hi[j]));
    out[j] = {lo[j], hi[j]};
  }
  return out;
}

void check_arm(const ControllerConfig& config) {
  const ParameterSet& p = config.params;
  if (config.dof == 0 || config.dof > kMaxJoints)
    fail(p, "dof", "expected 1.." + std::to_string(kMaxJoints) + " joints, got " + std::to_string(config.dof));
  if (!(config.period_s > 0.0)) fail(p, "period_s", "expected a control period > 0 s");
  for (std::size_t j = 0; j < config.dof; ++j)
    if (!(config.effort_limit_nm[j] > 0.0))
      fail(p, "effort_limit_nm", "expected a torque limit > 0 N m for every joint, joint " + std::to_string(j) +
                                     " has " + std::to_string(config.effort_limit_nm[j]));
}

NetworkShape read_shape(const ParameterSet& p, std::size_t joints) {
  NetworkShape shape;
  shape.joints = joints;
  shape.mf_per_variable = static_cast<std::size_t>(p.integer("mf_per_variable", 10, 1, 40));
  shape.cells_per_side = static_cast<std::size_t>(p.integer("cells_per_side", 50, 1, 1000));
  if (const std::size_t synapses = shape.gc_count() * shape.pc_count(); synapses > kMaxSynapses)
    fail(p, "cells_per_side", "expected a network of at most " + std::to_string(kMaxSynapses) +
                                  " PF-PC synapses (1 GiB of weights), got " + std::to_string(synapses) + " (" +
                                  std::to_string(shape.gc_count()) + " granule x " +
                                  std::to_string(shape.pc_count()) + " purkinje cells)");
  return shape;
}

SynapseWeights read_weights(const ParameterSet& p, const SynapseWeights& d) {
  SynapseWeights w;
  w.mf_gc_ns = p.number("w_mf_gc_ns", d.mf_gc_ns, 0.0, kBig);
  w.mf_dcn_ns = p.number("w_mf_dcn_ns", d.mf_dcn_ns, 0.0, kBig);
  w.pf_pc_init_ns = p.number("w_pf_pc_init_ns", d.pf_pc_init_ns, 0.0, kBig);
  w.pf_pc_min_ns = p.number("w_pf_pc_min_ns", d.pf_pc_min_ns, 0.0, kBig);
  w.pf_pc_max_ns = p.number("w_pf_pc_max_ns", d.pf_pc_max_ns, 0.0, kBig);
  w.pc_dcn_ns = p.number("w_pc_dcn_ns", d.pc_dcn_ns, 0.0, kBig);
  w.cf_pc_ns = p.number("w_cf_pc_ns", d.cf_pc_ns, 0.0, kBig);
  w.cf_dcn_ampa_ns = p.number("w_cf_dcn_ampa_ns", d.cf_dcn_ampa_ns, 0.0, kBig);
  w.cf_dcn_nmda_ns = p.number("w_cf_dcn_nmda_ns", d.cf_dcn_nmda_ns, 0.0, kBig);
  if (!(w.pf_pc_min_ns <= w.pf_pc_init_ns && w.pf_pc_init_ns <= w.pf_pc_max_ns))
    fail(p, "w_pf_pc_init_ns", "expected w_pf_pc_min_ns <= w_pf_pc_init_ns <= w_pf_pc_max_ns");
  return w;
}

PlasticityParams read_plasticity(const ParameterSet& p, const PlasticityParams& d) {
  PlasticityParams pl;
  pl.learning = p.flag("learning", d.learning);
  pl.ltp_ns = p.number("ltp_ns", d.ltp_ns, -kBig, kBig);
  pl.ltd_ns = p.number("ltd_ns", d.ltd_ns, -kBig, kBig);
  pl.ltd_tau_ms = p.number("ltd_tau_s", d.ltd_tau_ms * 1e-3, 1e-6, 10.0) * 1e3;
  pl.ltd_dk_ms = p.number("ltd_dk_s", d.ltd_dk_ms * 1e-3, 0.0, 10.0) * 1e3;
  pl.ltd_window_ms = p.number("ltd_window_s", d.ltd_window_ms * 1e-3, 1e-6, 10.0) * 1e3;
  pl.ltd_history_capacity = static_cast<std::size_t>(
      p.integer("ltd_history_capacity", static_cast<std::int64_t>(d.ltd_history_capacity), 1, 100'000'000));
  if (!(pl.ltd_tau_ms > pl.ltd_dk_ms)) fail(p, "ltd_dk_s", "expected ltd_dk_s < ltd_tau_s");
  if (!(pl.ltd_window_ms > pl.ltd_dk_ms)) fail(p, "ltd_window_s", "expected ltd_window_s > ltd_dk_s");
  return pl;
}

NetworkParams read_network(const ParameterSet& p, double period_s) {
  NetworkParams net;
  const NetworkParams d;
  net.step_ms = period_s * 1e3;
  net.substep_ms = p.number("substep_s", d.substep_ms * 1e-3, 1e-6, 0.0005) * 1e3;
  net.synaptic_delay_ms = p.number("synaptic_delay_s", d.synaptic_delay_ms * 1e-3, 1e-6, 1.0) * 1e3;
  net.granule = read_cell(p, "gc", d.granule);
  net.purkinje = read_cell(p, "pc", d.purkinje);
  net.dcn = read_cell(p, "dcn", d.dcn);
  net.weights = read_weights(p, d.weights);
  net.plasticity = read_plasticity(p, d.plasticity);
  return net;
}

void read_climbing(const ParameterSet& p, ClimbingFibreParams& cf) {
  cf.rate_min_hz = p.number("cf_rate_min_hz", cf.rate_min_hz, 0.0, 1e3);
  cf.rate_max_hz = p.number("cf_rate_max_hz", cf.rate_max_hz, cf.rate_min_hz, 1e3);
  cf.centre_min = p.number("cf_centre_min", cf.centre_min, 1e-12, kBig);
  cf.centre_max = p.number("cf_centre_max", cf.centre_max, cf.centre_min, kBig);
  cf.burst_max = static_cast<int>(p.integer("cf_burst_max", cf.burst_max, 1, 100));
}

// The envelope of each learned joint, widened to `min_span` where the trajectory does not move it.
void envelope_of_learned(const ControllerConfig& config, const CerebellarSettings& s, double min_span,
                         std::vector<FieldRange>& q, std::vector<FieldRange>& qdot) {
  const ReferenceEnvelope& env = config.envelope;
  for (std::size_t k = 0; k < s.learned_joints.size(); ++k) {
    const std::size_t j = s.learned_joints[k];
    q.push_back(envelope_range(env.position_min_rad[j], env.position_max_rad[j], min_span));
    qdot.push_back(envelope_range(env.velocity_min_rad_s[j], env.velocity_max_rad_s[j], min_span));
  }
}

// Receptive fields: the envelope unless the parameters say otherwise; the actual velocity
// overshoots the desired one, so its range is widened by a margin each side.
void read_mossy_fields(const ParameterSet& p, const std::vector<FieldRange>& env_q,
                       const std::vector<FieldRange>& env_qdot, CerebellarSettings& s) {
  const std::size_t n = env_q.size();
  const auto q = ranges(p, "mf_q_min", "mf_q_max", env_q);
  const auto qdot_des = ranges(p, "mf_qdot_des_min", "mf_qdot_des_max", env_qdot);
  const double margin = p.number("mf_qdot_act_margin", 0.1, 0.0, 10.0);
  std::vector<FieldRange> widened(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double span = qdot_des[j].max - qdot_des[j].min;
    widened[j] = {qdot_des[j].min - margin * span, qdot_des[j].max + margin * span};
  }
  const auto qdot_act = ranges(p, "mf_qdot_act_min", "mf_qdot_act_max", widened);
  s.mf_ranges.resize(n);
  for (std::size_t j = 0; j < n; ++j) s.mf_ranges[j] = {q[j], q[j], qdot_des[j], qdot_act[j]};
}

// Each learned joint's effort limit: the scales' defaults follow it (README, "Scales from the arm").
std::vector<double> learned_limits_nm(const ControllerConfig& config, const CerebellarSettings& s) {
  std::vector<double> limit_nm;
  for (std::size_t j : s.learned_joints) limit_nm.push_back(config.effort_limit_nm[j]);
  return limit_nm;
}

// The error and DCN torque scales; a task may state the paper's.
void read_scales(const ControllerConfig& config, CerebellarSettings& s) {
  const ParameterSet& p = config.params;
  const std::size_t n = s.learned_joints.size();
  s.error_kp = p.numbers("error_kp", n, std::vector<double>(n, kErrorKpPerRad), 0.0, kBig);
  s.error_kv = p.numbers("error_kv", n, std::vector<double>(n, kErrorKvPerRadPerS), 0.0, kBig);
  s.dcn_nm_per_spike = p.numbers("dcn_torque_nm_per_spike", n,
                                 scaled(learned_limits_nm(config, s), 1.0 / static_cast<double>(s.shape.cells_per_side)),
                                 0.0, kBig);
}

// The supervisor's brake, for a joint leaving its working range.
void read_brakes(const ControllerConfig& config, CerebellarSettings& s) {
  const ParameterSet& p = config.params;
  const std::size_t n = s.learned_joints.size();
  s.brake_kp = p.numbers("brake_kp", n, scaled(learned_limits_nm(config, s), kBrakeKpPerRad), 0.0, kBig);
  s.brake_kd = p.numbers("brake_kd", n, scaled(learned_limits_nm(config, s), kBrakeKdSPerRad), 0.0, kBig);
}

void read_engine(const ParameterSet& p, CerebellarSettings& s) {
  const std::string engine = p.text("engine", "fast");
  if (engine != "fast" && engine != "reference") fail(p, "engine", "expected fast or reference, got '" + engine + "'");
  s.engine = engine == "fast" ? EngineKind::kFast : EngineKind::kReference;
  const std::string pipeline = p.text("pipeline", "never");
  if (pipeline != "auto" && pipeline != "always" && pipeline != "never")
    fail(p, "pipeline", "expected auto, always or never, got '" + pipeline + "'");
  s.pipeline = pipeline == "always" ? PipelineMode::kAlways : pipeline == "auto" ? PipelineMode::kAuto : PipelineMode::kNever;
  if (s.pipeline == PipelineMode::kAlways && s.efferent_delay_steps == 0)
    fail(p, "pipeline", "always needs an efferent_delay_s of at least one control period (the torque of a step "
                        "computed beside the arm's can arrive one step later at the earliest)");
}

}  // namespace

CerebellarSettings read_settings(const ControllerConfig& config) {
  const ParameterSet& p = config.params;
  check_arm(config);
  CerebellarSettings s;
  s.learned_joints = learned_joints(config);
  s.shape = read_shape(p, s.learned_joints.size());
  s.network = read_network(p, config.period_s);
  read_climbing(p, s.climbing);
  read_scales(config, s);
  s.dcn_window_steps = static_cast<std::size_t>(p.integer("dcn_window_steps", 15, 1, 100'000));
  s.afferent_delay_steps = delay_steps(p, "afferent_delay_s", 0.05, config.period_s);
  s.efferent_delay_steps = delay_steps(p, "efferent_delay_s", 0.05, config.period_s);
  std::vector<FieldRange> env_q, env_qdot;
  envelope_of_learned(config, s, p.number("mf_min_span", 0.02, 1e-9, kBig), env_q, env_qdot);
  read_mossy_fields(p, env_q, env_qdot, s);
  read_brakes(config, s);
  const auto working = ranges(p, "working_min_rad", "working_max_rad", env_q);
  for (const FieldRange& r : working) {
    s.working_min_rad.push_back(r.min);
    s.working_max_rad.push_back(r.max);
  }
  s.held_kp = p.number("held_kp", s.held_kp, 0.0, kBig);
  s.held_kd = p.number("held_kd", s.held_kd, 0.0, kBig);
  s.weights_in = p.text("weights_in", "");
  read_engine(p, s);
  return s;
}

}  // namespace purkinje::cerebellar
