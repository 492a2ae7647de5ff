#include "tools/cerebellum_bench.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "config/config_paths.hpp"
#include "config/task_config.hpp"
#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/cerebellar/mossy_fibre_encoder.hpp"
#include "purkinje/cerebellar/xoshiro.hpp"
#include "purkinje/types/error.hpp"
#include "purkinje/types/percentile.hpp"
#include "run/child_program.hpp"
#include "tools/process_memory.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::cerebellar {
namespace {

constexpr std::size_t kArmJoints = app::kArmDof;  // Baxter's left arm; the trajectory files' columns

double now_s(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

TickTimes percentiles(std::vector<double> us) {
  TickTimes t;
  std::sort(us.begin(), us.end());
  t.p50_us = percentile_of_sorted(us, 0.5);
  t.p99_us = percentile_of_sorted(us, 0.99);
  t.p999_us = percentile_of_sorted(us, 0.999);
  t.max_us = percentile_of_sorted(us, 1.0);
  return t;
}

ControllerConfig bench_config(const std::vector<JointVector>& q, const std::vector<JointVector>& qdot,
                              const CerebellumBenchOptions& o) {
  // The circle task's own network: its learned joints (the paper's six) and stated scales.
  const app::TaskConfig circle = app::load_task(app::config_file("tasks/circle.yaml"));
  ControllerConfig c;
  c.dof = kArmJoints;
  c.period_s = 0.002;
  c.seed = o.seed;
  c.joint_names = circle.arm.joints;
  c.params = circle.parameters_for("cerebellar");
  const double limit_nm[] = {50, 50, 50, 50, 15, 15, 15};  // Baxter's joint torque limits
  for (std::size_t j = 0; j < kArmJoints; ++j) {
    double lo = q[0][j], hi = q[0][j], vlo = qdot[0][j], vhi = qdot[0][j];
    for (const auto& x : q) lo = std::min(lo, x[j]), hi = std::max(hi, x[j]);
    for (const auto& x : qdot) vlo = std::min(vlo, x[j]), vhi = std::max(vhi, x[j]);
    c.envelope.position_min_rad[j] = lo;
    c.envelope.position_max_rad[j] = hi;
    c.envelope.velocity_min_rad_s[j] = vlo;
    c.envelope.velocity_max_rad_s[j] = vhi;
    c.effort_limit_nm[j] = limit_nm[j];
  }
  c.params.set_text("engine", o.engine == EngineKind::kFast ? "fast" : "reference");
  c.params.set_text("pipeline", "never");  // the controller alone, on one core: what this bench states
  return c;
}

// The controller's input at step k: the desired trajectory, and an actual state `lag` late plus
// uniform noise (the closed loop's error, without the arm).
class BenchFeed {
 public:
  BenchFeed(std::vector<JointVector> q, std::vector<JointVector> qdot, const CerebellumBenchOptions& o, double period_s)
      : q_(std::move(q)), qdot_(std::move(qdot)), noise_rad_(o.noise_rad),
        lag_(static_cast<std::size_t>(std::lround(o.lag_s / period_s))), noise_(o.seed ^ 0x5eedull) {
    state.dof = kArmJoints;
    ref.dof = kArmJoints;
  }
  void sample(std::size_t k) {
    const std::size_t n = q_.size();
    ref.position_rad = q_[k % n];
    ref.velocity_rad_s = qdot_[k % n];
    const std::size_t late = (k + n * (1 + lag_ / n) - lag_) % n;
    for (std::size_t j = 0; j < kArmJoints; ++j) {
      state.position_rad[j] = q_[late][j] + noise_rad_ * (2.0 * noise_.uniform() - 1.0);
      state.velocity_rad_s[j] = qdot_[late][j];
    }
  }
  JointState state;
  JointReference ref;
  JointCommand cmd;

 private:
  std::vector<JointVector> q_, qdot_;
  double noise_rad_;
  std::size_t lag_;
  Xoshiro256 noise_;
};

// The steady ticks: every update() timed with the thread's CPU clock and the wall clock.
void time_ticks(CerebellarController& ctl, BenchFeed& feed, double period_s, CerebellumBenchResult& r) {
  std::vector<double> cpu_us(r.steps), wall_us(r.steps);
  double cpu_total = 0.0, wall_total = 0.0, error_sum = 0.0;
  const auto* fast = ctl.fast_network();
  for (std::size_t k = 0; k < r.steps; ++k) {
    feed.sample(k);
    UpdateInput in{static_cast<double>(k) * period_s, period_s, &feed.state, &feed.ref};
    const double c0 = now_s(CLOCK_THREAD_CPUTIME_ID), w0 = now_s(CLOCK_MONOTONIC);
    ctl.update(in, feed.cmd);
    const double c1 = now_s(CLOCK_THREAD_CPUTIME_ID), w1 = now_s(CLOCK_MONOTONIC);
    cpu_us[k] = 1e6 * (c1 - c0);
    wall_us[k] = 1e6 * (w1 - w0);
    cpu_total += c1 - c0;
    wall_total += w1 - w0;
    for (std::size_t j = 0; j < r.shape.joints; ++j) error_sum += std::abs(ctl.error()[j]);
    if (fast != nullptr) r.gc_classes_max = std::max(r.gc_classes_max, fast->granule_class_count());
  }
  r.seconds = static_cast<double>(r.steps) * period_s;
  r.rt_factor = r.seconds / cpu_total;
  r.rt_factor_wall = r.seconds / wall_total;
  r.cpu = percentiles(cpu_us);
  r.wall = percentiles(wall_us);
  const LayerSpikes& t = ctl.network()->total_spikes();
  r.spikes_per_s_mf = static_cast<double>(t.mf) / r.seconds;
  r.spikes_per_s_gc = static_cast<double>(t.gc) / r.seconds;
  r.spikes_per_s_pc = static_cast<double>(t.pc) / r.seconds;
  r.spikes_per_s_dcn = static_cast<double>(t.dcn) / r.seconds;
  r.spikes_per_s_cf = static_cast<double>(t.cf) / r.seconds;
  r.mean_abs_error = error_sum / static_cast<double>(r.steps * r.shape.joints);
}

// Worst case: every CF of every micro-complex in one step (its LTD is applied in that step),
// and the ticks after it; the controller's own ticks continue around it.
void time_worst_case(CerebellarController& ctl, BenchFeed& feed, double period_s, std::size_t bursts,
                     CerebellumBenchResult& r) {
  CerebellumEngine& net = *ctl.network();
  const auto* fast = ctl.fast_network();
  MossyFibreEncoder mossy(r.shape, ctl.settings().mf_ranges);
  std::vector<std::uint32_t> mf(r.shape.joints * NetworkShape::kVariables), all_cf(r.pc);
  for (std::size_t i = 0; i < r.pc; ++i) all_cf[i] = static_cast<std::uint32_t>(i);
  const auto update = [&](std::size_t k) {
    feed.sample(k);
    UpdateInput in{static_cast<double>(k) * period_s, period_s, &feed.state, &feed.ref};
    ctl.update(in, feed.cmd);
  };
  std::vector<double> worst;
  std::size_t k = r.steps;
  for (std::size_t b = 0; b < bursts; ++b) {
    for (std::size_t m = 0; m < 100; ++m, ++k) update(k);
    feed.sample(k);
    mossy.encode(feed.ref.position_rad, feed.state.position_rad, feed.ref.velocity_rad_s, feed.state.velocity_rad_s, mf);
    const std::uint64_t before = fast != nullptr ? fast->ltd_stats().updates : 0;
    const double c0 = now_s(CLOCK_THREAD_CPUTIME_ID), w0 = now_s(CLOCK_MONOTONIC);
    net.step(mf, all_cf);
    double burst_cpu = 1e6 * (now_s(CLOCK_THREAD_CPUTIME_ID) - c0);
    r.worst_tick_wall_us = std::max(r.worst_tick_wall_us, 1e6 * (now_s(CLOCK_MONOTONIC) - w0));
    for (std::size_t m = 0; m < 20; ++m) {  // the ticks after it, with the CF-driven PC and DCN activity
      feed.sample(++k);
      UpdateInput in{static_cast<double>(k) * period_s, period_s, &feed.state, &feed.ref};
      const double d0 = now_s(CLOCK_THREAD_CPUTIME_ID), e0 = now_s(CLOCK_MONOTONIC);
      ctl.update(in, feed.cmd);
      burst_cpu = std::max(burst_cpu, 1e6 * (now_s(CLOCK_THREAD_CPUTIME_ID) - d0));
      r.worst_tick_wall_us = std::max(r.worst_tick_wall_us, 1e6 * (now_s(CLOCK_MONOTONIC) - e0));
    }
    if (fast != nullptr)
      r.worst_ltd_updates_per_burst = std::max(r.worst_ltd_updates_per_burst, fast->ltd_stats().updates - before);
    worst.push_back(burst_cpu);
  }
  if (!worst.empty()) {
    r.worst_tick_cpu_us = *std::max_element(worst.begin(), worst.end());
    r.worst_tick_median_cpu_us = percentiles(worst).p50_us;
  }
  if (fast != nullptr) {
  }
  r.ltd_history_overflows = net.ltd_history_overflows();
}

}  // namespace

CerebellumBenchResult run_cerebellum_bench(const CerebellumBenchOptions& o) {
  const std::string circle = "trajectories/horizontalCircle_1000samples_2seconds_r12_";
  auto q = app::load_joint_samples(o.position_file.empty() ? app::config_file(circle + "position.txt") : o.position_file, kArmJoints, 1);
  auto qdot = app::load_joint_samples(o.velocity_file.empty() ? app::config_file(circle + "velocity.txt") : o.velocity_file, kArmJoints, 1);
  if (q.size() != qdot.size()) throw ConfigError("bench: position and velocity files differ in length");
  const ControllerConfig config = bench_config(q, qdot, o);

  CerebellumBenchResult r;
  CerebellarController ctl;
  const double t_build = now_s(CLOCK_MONOTONIC);
  ctl.configure(config);
  r.build_s = now_s(CLOCK_MONOTONIC) - t_build;
  const CerebellumEngine& net = *ctl.network();
  r.engine = net.kind() == EngineKind::kFast ? "fast" : "reference";
  r.shape = net.shape();
  r.gc = r.shape.gc_count();
  r.pc = r.shape.pc_count();
  r.synapses = net.weights().size();

  BenchFeed feed(std::move(q), std::move(qdot), o, config.period_s);
  feed.sample(0);
  ctl.activate(feed.state, feed.cmd);
  r.steps = static_cast<std::size_t>(std::lround(o.seconds / config.period_s));
  time_ticks(ctl, feed, config.period_s, r);
  time_worst_case(ctl, feed, config.period_s, o.worst_case_bursts, r);
  r.peak_rss_mb = app::process_memory().peak_mib;
  return r;
}

std::string to_json(const CerebellumBenchResult& r) {
  char buf[4096];
  std::snprintf(
      buf, sizeof buf,
      "{\"engine\": \"%s\", \"rt_factor\": %.2f, \"rt_factor_wall\": %.2f, "
      "\"tick_us_p50\": %.1f, \"tick_us_p99\": %.1f, \"tick_us_p999\": %.1f, \"tick_us_max\": %.1f, "
      "\"tick_wall_us\": {\"p50\": %.1f, \"p99\": %.1f, \"p999\": %.1f, \"max\": %.1f}, "
      "\"clock\": \"CLOCK_THREAD_CPUTIME_ID\", \"peak_rss_mb\": %.1f, \"build_s\": %.3f, "
      "\"spikes_per_s\": {\"mf\": %.0f, \"gc\": %.0f, \"pc\": %.0f, \"dcn\": %.0f, \"cf\": %.0f}, "
      "\"mean_abs_error\": %.4f, \"gc_classes_max\": %zu, "
      "\"worst_case\": {\"what\": \"CF burst in all micro-complexes\", \"tick_us_max\": %.1f, "
      "\"tick_us_median\": %.1f, \"tick_wall_us_max\": %.1f, \"ltd_updates_per_burst\": %llu}, "
      "\"ltd_history_overflows\": %llu, "
      "\"config\": {\"joints\": %zu, \"mf\": %zu, \"gc\": %zu, \"pc\": %zu, \"dcn\": %zu, \"cf\": %zu, "
      "\"synapses_pf_pc\": %zu, \"learning\": true, \"seconds\": %.2f, "
      "\"steps\": %zu, \"period_s\": 0.002, \"input\": \"circle trajectory, actual lagged + noise\"}}",
      r.engine.c_str(), r.rt_factor, r.rt_factor_wall, r.cpu.p50_us, r.cpu.p99_us, r.cpu.p999_us, r.cpu.max_us,
      r.wall.p50_us, r.wall.p99_us, r.wall.p999_us, r.wall.max_us, r.peak_rss_mb, r.build_s, r.spikes_per_s_mf,
      r.spikes_per_s_gc, r.spikes_per_s_pc, r.spikes_per_s_dcn, r.spikes_per_s_cf, r.mean_abs_error,
      r.gc_classes_max, r.worst_tick_cpu_us, r.worst_tick_median_cpu_us, r.worst_tick_wall_us,
      static_cast<unsigned long long>(r.worst_ltd_updates_per_burst),
      static_cast<unsigned long long>(r.ltd_history_overflows), r.shape.joints, r.shape.mf_count(), r.gc, r.pc, r.pc,
      r.pc, r.synapses, r.seconds, r.steps);
  return buf;
}

InstructionCount count_update_instructions(const std::vector<std::string>& command, std::size_t ticks) {
  char out_file[] = "/tmp/purkinje-callgrind-XXXXXX";
  const int fd = mkstemp(out_file);
  if (fd < 0) throw ResourceError("callgrind: cannot create a temporary file in /tmp");
  close(fd);
  std::vector<std::string> argv = {"valgrind", "--tool=callgrind",
                                   "--toggle-collect=purkinje::cerebellar::CerebellarController::update*",
                                   "--callgrind-out-file=" + std::string(out_file)};
  argv.insert(argv.end(), command.begin(), command.end());
  const int status = app::run_program(argv, "", "/dev/null");
  std::ifstream in(out_file);
  InstructionCount count;
  count.ticks = ticks;
  std::string line;
  bool found = false;
  while (std::getline(in, line))
    if (line.rfind("totals:", 0) == 0 || line.rfind("summary:", 0) == 0) {
      count.instructions = std::stoull(line.substr(line.find(':') + 1));
      found = true;
    }
  std::remove(out_file);
  if (status != 0 || !found)
    throw ResourceError("callgrind: valgrind --tool=callgrind " + command.front() + " ... failed (exit " +
                        std::to_string(status) + "; is valgrind installed? Debian: valgrind)");
  count.per_tick = ticks == 0 ? 0.0 : static_cast<double>(count.instructions) / static_cast<double>(ticks);
  return count;
}

std::string to_text(const CerebellumBenchResult& r) {
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "cerebellum (%s engine): %zu joints, %zu MF, %zu GC, %zu PC/DCN/CF, %zu PF-PC synapses, learning on\n"
                "  %.2f s simulated (%zu ticks), built in %.3f s, peak RSS %.1f MB\n"
                "  real-time factor %.1f (thread CPU), %.1f (wall)\n"
                "  tick CPU us: p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f   (wall: p50 %.1f p99 %.1f p99.9 %.1f max %.1f)\n"
                "  spikes/s: mf %.0f  gc %.0f  pc %.0f  dcn %.0f  cf %.0f;  mean |error| %.4f;  GC classes <= %zu\n"
                "  worst case (CF burst in all micro-complexes): tick CPU max %.1f us, median %.1f us (wall max %.1f us);"
                " %llu LTD updates per burst, applied in its step; history overflows %llu\n",
                r.engine.c_str(), r.shape.joints, r.shape.mf_count(), r.gc, r.pc, r.synapses,
                r.seconds, r.steps, r.build_s, r.peak_rss_mb, r.rt_factor, r.rt_factor_wall, r.cpu.p50_us,
                r.cpu.p99_us, r.cpu.p999_us, r.cpu.max_us, r.wall.p50_us, r.wall.p99_us, r.wall.p999_us,
                r.wall.max_us, r.spikes_per_s_mf, r.spikes_per_s_gc, r.spikes_per_s_pc, r.spikes_per_s_dcn,
                r.spikes_per_s_cf, r.mean_abs_error, r.gc_classes_max, r.worst_tick_cpu_us,
                r.worst_tick_median_cpu_us, r.worst_tick_wall_us,
                static_cast<unsigned long long>(r.worst_ltd_updates_per_burst),
                static_cast<unsigned long long>(r.ltd_history_overflows));
  return buf;
}

}  // namespace purkinje::cerebellar
