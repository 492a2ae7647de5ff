#include "run/run_summary.hpp"

#include <algorithm>
#include <variant>

#include "run/json_writer.hpp"
#include "trial/trajectory.hpp"

#ifndef PURKINJE_VERSION
#define PURKINJE_VERSION "unknown"
#endif
#ifndef PURKINJE_YAML_CPP_VERSION
#define PURKINJE_YAML_CPP_VERSION "unknown"
#endif
#ifndef PURKINJE_SIMBODY_VERSION
#define PURKINJE_SIMBODY_VERSION "unknown"
#endif

namespace purkinje::app {

namespace {

std::vector<double> vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

void write_perturbation(JsonWriter& j, const ScheduledPerturbation& p) {
  j.begin_object();
  j.key("trials").begin_array().value(p.trials.first).value(p.trials.last).end_array();
  if (const auto* x = std::get_if<sim::Payload>(&p.what)) {
    j.field("type", "payload").field("mass_kg", x->mass_kg).field("rod_length_m", x->rod_length_m);
  } else if (const auto* x = std::get_if<sim::ElasticBand>(&p.what)) {
    j.field("type", "elastic_band").field("anchor_m", vec(x->anchor_m));
    j.field("stiffness_n_per_m", x->stiffness_n_per_m).field("rest_length_m", x->rest_length_m);
  } else if (const auto* x = std::get_if<sim::Push>(&p.what)) {
    j.field("type", "push").field("force_n", vec(x->force_n)).field("start_s", x->start_s);
    j.field("duration_s", x->duration_s);
  } else if (const auto* x = std::get_if<sim::Block>(&p.what)) {
    j.field("type", "block").field("point_m", vec(x->point_m)).field("normal", vec(x->normal));
    j.field("stiffness_n_per_m", x->stiffness_n_per_m).field("damping_ns_per_m", x->damping_ns_per_m);
  }
  j.field("origin", p.origin);
  j.end_object();
}

void write_arm(JsonWriter& j, const TaskConfig& task) {
  const sim::ArmConfig& a = task.arm;
  j.key("arm").begin_object();
  j.field("file", task.arm_file).field("urdf", a.urdf_path).field("base_link", a.base_link);
  j.key("joints").begin_array();
  for (const std::string& n : a.joints) j.value(n);
  j.end_array();
  std::vector<double> k, inertia, damping, p, i, d;
  for (const sim::SeaParams& s : a.sea) {
    k.push_back(s.stiffness_nm_per_rad);
    inertia.push_back(s.rotor_inertia_kgm2);
    damping.push_back(s.damping_nms_per_rad);
  }
  for (const sim::PidGains& g : a.position_gains) {
    p.push_back(g.p);
    i.push_back(g.i);
    d.push_back(g.d);
  }
  j.key("sea").begin_object().field("stiffness_nm_per_rad", k).field("rotor_inertia_kgm2", inertia);
  j.field("damping_nms_per_rad", damping).end_object();
  j.key("position_gains").begin_object().field("p", p).field("i", i).field("d", d).end_object();
  j.field("position_loop_rate_hz", a.position_loop_rate_hz);
  j.field("gravity_compensation_in_torque_mode", a.gravity_compensation_in_torque_mode);
  j.key("s1_assist_spring").begin_object().field("enabled", a.s1_assist.enabled);
  j.field("offset_nm", a.s1_assist.offset_nm).field("slope_nm_per_rad", a.s1_assist.slope_nm_per_rad).end_object();
  j.field("dynamics", a.dynamics ? a.dynamics->source : std::string("urdf"));
  j.field("initial_position_rad", a.initial_position_rad);
  j.field("control_period_s", a.control_period_s).field("integrator", a.integrator);
  j.field("integrator_accuracy", a.integrator_accuracy);
  j.field("integrator_max_step_s", a.integrator_max_step_s);
  j.end_object();
}

void write_parameters(JsonWriter& j, const TaskConfig& task, const std::string& controller) {
  j.key("parameters").begin_object();
  auto it = task.controller_values.find(controller);
  if (it != task.controller_values.end()) {
    for (const auto& [key, v] : it->second) {
      j.key(key);
      switch (v.kind) {
        case ParameterSet::Kind::kNumbers:
          if (v.numbers.size() == 1) j.value(v.numbers[0]);
          else j.value(v.numbers);
          break;
        case ParameterSet::Kind::kFlag: j.value(v.flag); break;
        case ParameterSet::Kind::kText: j.value(v.text); break;
      }
    }
  }
  j.end_object();
}

void write_events(JsonWriter& j, const char* key, const std::vector<RunFault>& events) {
  j.key(key).begin_array();
  for (const RunFault& f : events)
    j.begin_object().field("trial", f.trial).field("tick", f.tick).field("kind", f.kind).field("from", f.from)
        .field("to", f.to).field("what", f.what).end_object();
  j.end_array();
}

void write_task(JsonWriter& j, const TaskConfig& task) {
  j.key("task").begin_object();
  j.field("file", task.file).field("name", task.name);
  j.key("trajectory").begin_object().field("position", task.position_path);
  j.field("velocity", task.velocity_path.empty() ? std::string("finite differences") : task.velocity_path);
  j.field("sample_period_s", task.sample_period_s).field("samples_per_trial", std::uint64_t{task.samples_per_trial});
  j.end_object();
  j.field("trial_order", to_string(task.order)).field("segments", std::uint64_t{task.segments});
  j.field("trials", task.trials).field("seed", task.seed).field("aligned_delay_s", task.aligned_delay_s);
  j.key("perturbations").begin_array();
  for (const ScheduledPerturbation& p : task.perturbations) write_perturbation(j, p);
  j.end_array();
  write_arm(j, task);
  j.end_object();

}

void write_loop(JsonWriter& j, const TaskConfig& task, const RtReport& rt, const RunTotals& totals) {
  j.key("loop").begin_object().field("hal", totals.hal).field("clock", totals.clock).field("rate_hz", 1.0 / task.sample_period_s);
  j.field("fallback", totals.fallback).field("max_torque_rate_nm_s", totals.max_torque_rate_nm_s);
  j.field("max_torque_step_nm", totals.max_torque_step_nm);
  j.field("overrun_fault_ticks", static_cast<std::uint64_t>(totals.overrun_fault_ticks));
  j.field("sched_fifo", rt.fifo_granted).field("memory_locked", rt.memory_locked);
  j.key("rt_warnings").begin_array();
  for (const std::string& w : rt.warnings) j.value(w);
  j.end_array();
  // What --realtime got, and never a claim of real time the machine did not give.
  j.field("real_time", rt.real_time).field("sched_fifo_priority", rt.priority).field("cpu_pinned", rt.affinity_set);
  j.field("preempt_rt", rt.environment.preempt_rt).field("kernel_version", rt.environment.kernel_version);
  j.key("not_real_time_because").begin_array();
  for (const std::string& w : rt.not_real_time_because) j.value(w);
  j.end_array().key("cpu_governors").begin_array();
  for (const std::string& g : rt.environment.governors) j.value(g);
  j.end_array().end_object();

  if (totals.hal == "dds") {
    j.key("dds").begin_object();
    for (const auto& [key, value] : totals.dds_settings) j.field(key, value);
    j.key("counters").begin_object();
    for (const auto& [key, value] : totals.dds_counters) j.field(key, value);
    j.end_object().end_object();
  }

}

void write_totals(JsonWriter& j, const TaskConfig& task, const TickStats& ticks, const RunTotals& totals) {
  const double rtf = totals.wall_time_s > 0.0 ? totals.simulated_time_s / totals.wall_time_s : 0.0;
  j.key("totals").begin_object();
  j.field("trials", totals.trials_completed).field("trials_requested", totals.trials_requested);
  j.field("interrupted", totals.interrupted);
  if (!totals.error.empty()) j.field("error", totals.error);
  j.field("stopped_by_request", totals.stopped_by_request);
  write_events(j, "faults", totals.faults);
  write_events(j, "events", totals.events);
  j.field("events_unrecorded", totals.events_unrecorded).field("events_dropped", totals.events_dropped);
  j.field("stale_ticks", totals.stale_ticks);
  j.key("estop").begin_object().field("latched", totals.estopped);
  if (totals.estopped) j.field("trial", totals.estop_trial).field("tick", totals.estop_tick);
  j.end_object();
  j.key("checkpoints").begin_object().field("every_trials", totals.checkpoint_every_trials);
  j.field("written", totals.checkpoints_written).field("resumes", totals.resumes);
  j.field("resumed_at_trial", totals.resumed_at_trial);
  if (!totals.restored_state_fnv.empty()) j.field("restored_state_fnv1a64", totals.restored_state_fnv);
  j.end_object();
  j.field("wall_time_s", totals.wall_time_s).field("simulated_time_s", totals.simulated_time_s);
  j.field("real_time_factor", rtf);
  j.field("mae_first10_rad", mean_mae(totals.results, 10, true, false));
  j.field("mae_last10_rad", mean_mae(totals.results, 10, false, false));
  j.field("mae_aligned_first10_rad", mean_mae(totals.results, 10, true, true));
  j.field("mae_aligned_last10_rad", mean_mae(totals.results, 10, false, true));
  j.field("overruns", totals.overruns).field("telemetry_mode", totals.telemetry_mode);
  j.field("telemetry_rows", totals.telemetry_rows).field("telemetry_dropped", totals.telemetry_dropped);
  j.field("telemetry_error", totals.telemetry_error);
  j.field("tick_count", ticks.count()).field("tick_p50_us", ticks.percentile(50.0));
  j.field("tick_p99_us", ticks.percentile(99.0)).field("tick_p99_9_us", ticks.percentile(99.9));
  j.field("tick_max_us", ticks.max_us());
  j.field("controller_state_saved", totals.controller_state_saved);
  if (task.segments > 1) {  // which movement each trial played (trials.csv's columns are fixed)
    j.key("trial_segments").begin_array();
    for (std::uint32_t s : totals.segments) j.value(std::uint64_t{s});
    j.end_array();
  }
  j.end_object();
}

}  // namespace

double mean_mae(const std::vector<TrialResult>& results, std::size_t n, bool first, bool aligned) {
  const std::size_t count = std::min(n, results.size());
  if (count == 0) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const TrialResult& r = first ? results[i] : results[results.size() - count + i];
    sum += aligned ? r.mae_aligned_rad : r.mae_rad;
  }
  return sum / static_cast<double>(count);
}

std::string summary_json(const TaskConfig& task, const std::string& controller, const PluginInfo& plugin,
                         const RtReport& rt, const TickStats& ticks, const RunTotals& totals) {
  JsonWriter j;
  j.begin_object();
  j.key("versions").begin_object().field("purkinje", PURKINJE_VERSION).field("yaml_cpp", PURKINJE_YAML_CPP_VERSION);
  j.field("simbody", PURKINJE_SIMBODY_VERSION).field("controller_abi", static_cast<std::uint64_t>(plugin.abi_version));
  j.end_object();
  write_task(j, task);
  j.key("controller").begin_object().field("name", controller).field("plugin", plugin.path);
  write_parameters(j, task, controller);
  j.end_object();
  j.key("controllers").begin_array();
  for (const std::string& name : totals.controllers) j.value(name);
  j.end_array();
  j.key("switches").begin_array();
  for (const ScheduledSwitch& s : task.switches)
    j.begin_object().field("trial", s.trial).field("controller", s.controller).field("origin", s.origin).end_object();
  j.end_array();

  write_loop(j, task, rt, totals);
  write_totals(j, task, ticks, totals);
  j.end_object();
  return j.str();
}

}  // namespace purkinje::app
