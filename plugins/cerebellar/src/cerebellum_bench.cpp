#include "purkinje/cerebellar/cerebellum_bench.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/cerebellar/mossy_fibre_encoder.hpp"
#include "purkinje/cerebellar/xoshiro.hpp"

#ifndef PURKINJE_TRAJECTORY_DIR
#define PURKINJE_TRAJECTORY_DIR "config/trajectories"
#endif

namespace purkinje::cerebellar {
namespace {

constexpr std::size_t kArmJoints = 7;  // Baxter's left arm; the file's column count

std::vector<JointVector> read_samples(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the trajectory file");
  std::vector<JointVector> out;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    JointVector x{};
    std::size_t j = 0;
    double v = 0.0;
    while (fields >> v) {
      if (j < kArmJoints) x[j] = v;
      ++j;
    }
    if (j != kArmJoints || !fields.eof())
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected " + std::to_string(kArmJoints) +
                               " numbers (s0 s1 e0 e1 w0 w1 w2)");
    out.push_back(x);
  }
  if (out.empty()) throw std::runtime_error(path + ": no samples");
  return out;
}

double now_s(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

TickTimes percentiles(std::vector<double> us) {
  TickTimes t;
  if (us.empty()) return t;
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) { return us[std::min(us.size() - 1, static_cast<std::size_t>(q * us.size()))]; };
  t.p50_us = at(0.5);
  t.p99_us = at(0.99);
  t.p999_us = at(0.999);
  t.max_us = us.back();
  return t;
}

ControllerConfig bench_config(const std::vector<JointVector>& q, const std::vector<JointVector>& qdot,
                              const CerebellumBenchOptions& o) {
  ControllerConfig c;
  c.dof = kArmJoints;
  c.period_s = 0.002;
  c.seed = o.seed;
  c.joint_names = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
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

}  // namespace

CerebellumBenchResult run_cerebellum_bench(const CerebellumBenchOptions& o) {
  const std::string dir = PURKINJE_TRAJECTORY_DIR;
  const auto q = read_samples(o.position_file.empty() ? dir + "/horizontalCircle_1000samples_2seconds_r12_position.txt"
                                                      : o.position_file);
  const auto qdot = read_samples(o.velocity_file.empty()
                                     ? dir + "/horizontalCircle_1000samples_2seconds_r12_velocity.txt"
                                     : o.velocity_file);
  if (q.size() != qdot.size()) throw std::runtime_error("bench: position and velocity files differ in length");
  const ControllerConfig config = bench_config(q, qdot, o);

  CerebellumBenchResult r;
  CerebellarController ctl;
  const double t_build = now_s(CLOCK_MONOTONIC);
  ctl.configure(config);
  r.build_s = now_s(CLOCK_MONOTONIC) - t_build;
  CerebellumEngine& net = *ctl.network();
  r.engine = net.kind() == EngineKind::kFast ? "fast" : "reference";
  r.shape = net.shape();
  r.gc = r.shape.gc_count();
  r.pc = r.shape.pc_count();
  r.synapses = net.weights().size();

  const std::size_t n = q.size();
  const auto lag = static_cast<std::size_t>(std::lround(o.lag_s / config.period_s));
  Xoshiro256 noise(o.seed ^ 0x5eedull);
  JointState state;
  state.dof = kArmJoints;
  JointReference ref;
  ref.dof = kArmJoints;
  JointCommand cmd;
  const auto sample = [&](std::size_t k) {
    ref.position_rad = q[k % n];
    ref.velocity_rad_s = qdot[k % n];
    const std::size_t late = (k + n * (1 + lag / n) - lag) % n;
    for (std::size_t j = 0; j < kArmJoints; ++j) {
      state.position_rad[j] = q[late][j] + o.noise_rad * (2.0 * noise.uniform() - 1.0);
      state.velocity_rad_s[j] = qdot[late][j];
    }
  };
  sample(0);
  ctl.activate(state, cmd);

  r.steps = static_cast<std::size_t>(std::lround(o.seconds / config.period_s));
  std::vector<double> cpu_us(r.steps), wall_us(r.steps);
  double cpu_total = 0.0, wall_total = 0.0, error_sum = 0.0;
  const auto* fast = ctl.fast_network();
  for (std::size_t k = 0; k < r.steps; ++k) {
    sample(k);
    UpdateInput in{static_cast<double>(k) * config.period_s, config.period_s, &state, &ref};
    const double c0 = now_s(CLOCK_THREAD_CPUTIME_ID), w0 = now_s(CLOCK_MONOTONIC);
    ctl.update(in, cmd);
    const double c1 = now_s(CLOCK_THREAD_CPUTIME_ID), w1 = now_s(CLOCK_MONOTONIC);
    cpu_us[k] = 1e6 * (c1 - c0);
    wall_us[k] = 1e6 * (w1 - w0);
    cpu_total += c1 - c0;
    wall_total += w1 - w0;
    for (std::size_t j = 0; j < r.shape.joints; ++j) error_sum += std::abs(ctl.error()[j]);
    if (fast != nullptr) r.gc_classes_max = std::max(r.gc_classes_max, fast->granule_class_count());
  }
  r.seconds = static_cast<double>(r.steps) * config.period_s;
  r.rt_factor = r.seconds / cpu_total;
  r.rt_factor_wall = r.seconds / wall_total;
  r.cpu = percentiles(cpu_us);
  r.wall = percentiles(wall_us);
  const LayerSpikes& t = net.total_spikes();
  r.spikes_per_s_mf = static_cast<double>(t.mf) / r.seconds;
  r.spikes_per_s_gc = static_cast<double>(t.gc) / r.seconds;
  r.spikes_per_s_pc = static_cast<double>(t.pc) / r.seconds;
  r.spikes_per_s_dcn = static_cast<double>(t.dcn) / r.seconds;
  r.spikes_per_s_cf = static_cast<double>(t.cf) / r.seconds;
  r.mean_abs_error = error_sum / static_cast<double>(r.steps * r.shape.joints);

  // Worst case: every CF of every micro-complex in one step (its LTD is applied in that
  // step), and the ticks after it; the controller's own ticks continue around it.
  MossyFibreEncoder mossy(r.shape, ctl.settings().mf_ranges);
  std::vector<std::uint32_t> mf(r.shape.joints * NetworkShape::kVariables), all_cf(r.pc);
  for (std::size_t i = 0; i < r.pc; ++i) all_cf[i] = static_cast<std::uint32_t>(i);
  std::vector<double> worst;
  std::size_t k = r.steps;
  for (std::size_t b = 0; b < o.worst_case_bursts; ++b) {
    for (std::size_t m = 0; m < 100; ++m, ++k) {
      sample(k);
      UpdateInput in{static_cast<double>(k) * config.period_s, config.period_s, &state, &ref};
      ctl.update(in, cmd);
    }
    sample(k);
    mossy.encode(ref.position_rad, state.position_rad, ref.velocity_rad_s, state.velocity_rad_s, mf);
    const std::uint64_t before = fast != nullptr ? fast->ltd_stats().updates : 0;
    const double c0 = now_s(CLOCK_THREAD_CPUTIME_ID), w0 = now_s(CLOCK_MONOTONIC);
    net.step(mf, all_cf);
    double burst_cpu = 1e6 * (now_s(CLOCK_THREAD_CPUTIME_ID) - c0);
    r.worst_tick_wall_us = std::max(r.worst_tick_wall_us, 1e6 * (now_s(CLOCK_MONOTONIC) - w0));
    for (std::size_t m = 0; m < 20; ++m) {  // the ticks after it, with the CF-driven PC and DCN activity
      sample(++k);
      UpdateInput in{static_cast<double>(k) * config.period_s, config.period_s, &state, &ref};
      const double d0 = now_s(CLOCK_THREAD_CPUTIME_ID), e0 = now_s(CLOCK_MONOTONIC);
      ctl.update(in, cmd);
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
  r.ltd_history_overflows = net.ltd_history_overflows();

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  r.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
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

InstructionCount count_update_instructions(const std::string& command, std::size_t ticks) {
  char out_file[] = "/tmp/purkinje-callgrind-XXXXXX";
  const int fd = mkstemp(out_file);
  if (fd < 0) throw std::runtime_error("callgrind: cannot create a temporary file in /tmp");
  close(fd);
  const std::string cmd = "valgrind --tool=callgrind --toggle-collect='purkinje::cerebellar::CerebellarController::update*' "
                          "--callgrind-out-file=" + std::string(out_file) + " " + command + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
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
    throw std::runtime_error("callgrind: `" + cmd + "` failed (exit " + std::to_string(status) +
                             "; is valgrind installed? Debian: valgrind)");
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
