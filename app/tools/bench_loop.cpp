#include "tools/bench_loop.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "config/config_paths.hpp"
#include "config/task_config.hpp"
#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/types/error.hpp"
#include "purkinje/types/error.hpp"
#include "run/controller_factory.hpp"
#include "run/json_writer.hpp"
#include "trial/in_process_arm.hpp"
#include "trial/metrics_observer.hpp"
#include "trial/trajectory.hpp"
#include "trial/trial_order.hpp"
#include "trial/trial_reference.hpp"

namespace purkinje::app {
namespace {

double now_us(clockid_t clock) noexcept {
  timespec t{};
  clock_gettime(clock, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

// Per-tick times, sized before the loop runs so the timing allocates nothing in it.
struct TickTimes {
  explicit TickTimes(std::size_t ticks) : tick_cpu(ticks), tick_wall(ticks), arm_cpu(ticks), controller_cpu(ticks) {}
  std::vector<double> tick_cpu, tick_wall, arm_cpu, controller_cpu;
  std::size_t count = 0;
  double controller_us = 0.0;  // this tick's update(), until the write records it
};

// The arm as the loop sees it, timing read() (the tick's start) to write() (its end, after
// the simulation stepped one period).
class TimedArm final : public HardwareInterface {
 public:
  TimedArm(HardwareInterface& arm, TickTimes& times) : arm_(arm), times_(times) {}
  const char* name() const noexcept override { return arm_.name(); }
  std::size_t dof() const noexcept override { return arm_.dof(); }
  std::vector<std::string> joint_names() const override { return arm_.joint_names(); }
  JointVector effort_limit_nm() const noexcept override { return arm_.effort_limit_nm(); }
  bool supports(CommandMode mode) const noexcept override { return arm_.supports(mode); }
  bool steps_time() const noexcept override { return arm_.steps_time(); }

  Status read(JointState& state) noexcept override {
    start_wall_ = now_us(CLOCK_MONOTONIC);
    start_cpu_ = now_us(CLOCK_THREAD_CPUTIME_ID);
    const Status s = arm_.read(state);
    read_cpu_ = now_us(CLOCK_THREAD_CPUTIME_ID) - start_cpu_;
    times_.controller_us = 0.0;
    return s;
  }
  Status write(const JointCommand& command) noexcept override {
    const double c0 = now_us(CLOCK_THREAD_CPUTIME_ID);
    const Status s = arm_.write(command);
    const double c1 = now_us(CLOCK_THREAD_CPUTIME_ID), w1 = now_us(CLOCK_MONOTONIC);
    if (times_.count < times_.tick_cpu.size()) {
      const std::size_t k = times_.count++;
      times_.tick_cpu[k] = c1 - start_cpu_;
      times_.tick_wall[k] = w1 - start_wall_;
      times_.arm_cpu[k] = read_cpu_ + (c1 - c0);
      times_.controller_cpu[k] = times_.controller_us;
    }
    return s;
  }

 private:
  HardwareInterface& arm_;
  TickTimes& times_;
  double start_wall_ = 0.0, start_cpu_ = 0.0, read_cpu_ = 0.0;
};

// The controller as the loop sees it, timing update().
class TimedController final : public Controller {
 public:
  TimedController(Controller& controller, TickTimes& times) : controller_(controller), times_(times) {}
  const char* name() const noexcept override { return controller_.name(); }
  CommandMode claimed_interface() const noexcept override { return controller_.claimed_interface(); }
  void configure(const ControllerConfig& config) override { controller_.configure(config); }
  Status activate(const JointState& state, const JointCommand& last) noexcept override {
    return controller_.activate(state, last);
  }
  Status update(const UpdateInput& input, JointCommand& command) noexcept override {
    const double c0 = now_us(CLOCK_THREAD_CPUTIME_ID);
    const Status s = controller_.update(input, command);
    times_.controller_us += now_us(CLOCK_THREAD_CPUTIME_ID) - c0;
    return s;
  }
  void deactivate() noexcept override { controller_.deactivate(); }
  void cleanup() override { controller_.cleanup(); }

 private:
  Controller& controller_;
  TickTimes& times_;
};

struct Percentiles {
  double p50 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
};

Percentiles summarise(std::vector<double> us) {
  Percentiles p;
  if (us.empty()) return p;
  double sum = 0.0;
  for (double x : us) sum += x;
  p.mean = sum / static_cast<double>(us.size());
  p.p50 = percentile(us, 0.5);
  p.p99 = percentile(us, 0.99);
  p.p999 = percentile(us, 0.999);
  p.max = percentile(us, 1.0);
  return p;
}

double sum_of(const std::vector<double>& xs) {
  double s = 0.0;
  for (double x : xs) s += x;
  return s;
}

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "purkinje: bench loop: %s\n", message.c_str());
  return code;
}

}  // namespace

int bench_loop(const BenchLoopOptions& options) {
  const std::string task_file = options.task_file.empty() ? default_task_file() : options.task_file;
  TaskConfig task;
  Trajectory trajectory;
  std::unique_ptr<InProcessArm> arm;
  cerebellar::CerebellarController controller;
  try {
    task = load_task(task_file);
    trajectory = make_trajectory(task.position_path, task.velocity_path, task.sample_period_s, task.samples_per_trial,
                                 task.segments);
  } catch (const ConfigError& e) {
    return fail(2, e.what());
  }
  const auto ticks = static_cast<std::uint64_t>(std::llround(options.seconds / task.sample_period_s));
  const std::uint64_t trials = std::max<std::uint64_t>(1, (ticks + task.samples_per_trial - 1) / task.samples_per_trial);
  const std::vector<std::uint32_t> segments = trial_segments(task.order, task.segments, trials, task.seed);
  TrialReference reference(trajectory, segments);
  const JointReference& start = trajectory.sample(segments.front(), 0);
  task.arm.initial_position_rad.assign(start.position_rad.begin(), start.position_rad.begin() + trajectory.dof);
  double build_s = 0.0;
  try {
    arm = make_in_process_arm(task.arm);
    arm->reset(start.position_rad);
    // The run's configuration of the controller: the arm and task part, the task's parameters.
    ControllerConfig config = base_controller_config(arm->hardware(), task, trajectory);
    config.params = task.parameters_for("cerebellar");
    if (!options.pipeline.empty()) config.params.set_text("pipeline", options.pipeline);
    const double t0 = now_us(CLOCK_MONOTONIC);
    controller.configure(config);
    build_s = 1e-6 * (now_us(CLOCK_MONOTONIC) - t0);
  } catch (const std::exception& e) {
    return fail(2, task_file + ": " + e.what());
  }

  TickTimes times(ticks);
  TimedArm timed_arm(arm->hardware(), times);
  TimedController timed_controller(controller, times);
  LoopConfig loop_config;
  loop_config.rate_hz = 1.0 / task.sample_period_s;
  loop_config.clock = ClockMode::kLockstep;
  ControlLoop loop(timed_arm, loop_config);
  const auto delay_samples = static_cast<std::size_t>(std::lround(task.aligned_delay_s / task.sample_period_s));
  TrialMetrics metrics(kMaeJoints, delay_samples, task.samples_per_trial);
  MetricsObserver observer(metrics, arm.get());
  std::vector<TrialResult> results;
  try {
    loop.set_command_guard({task.max_torque_rate_nm_s, true});
    const Status attached = loop.set_controller(&timed_controller);
    if (!attached) throw LoopError(attached.message);
    loop.set_reference(&reference);
    loop.set_observer(&observer);
    TrialPerturbations previous;
    const double wall0 = now_us(CLOCK_MONOTONIC), process0 = now_us(CLOCK_PROCESS_CPUTIME_ID);
    for (std::uint64_t trial = 0; trial < trials; ++trial) {
      const TrialPerturbations now = task.perturbations_for(trial);
      arm->begin_trial(now, trial == 0 ? nullptr : &previous);
      previous = now;
      reference.begin_trial(trial, loop.ticks_done());
      metrics.begin_trial();
      const std::uint64_t n = std::min<std::uint64_t>(task.samples_per_trial, ticks - loop.ticks_done());
      const Status status = loop.run_ticks(n);
      if (!status) throw LoopError("trial " + std::to_string(trial) + ": " + status.message);
      if (n == task.samples_per_trial) results.push_back(metrics.result());
    }
    const double wall_s = 1e-6 * (now_us(CLOCK_MONOTONIC) - wall0);
    // Every thread's: with the network on a second core, the loop thread's CPU is not all the work.
    const double process_cpu_s = 1e-6 * (now_us(CLOCK_PROCESS_CPUTIME_ID) - process0);

    const double simulated_s = static_cast<double>(times.count) * task.sample_period_s;
    const Percentiles cpu = summarise(times.tick_cpu), wall = summarise(times.tick_wall);
    const Percentiles arm_cpu = summarise(times.arm_cpu), ctl_cpu = summarise(times.controller_cpu);
    const double cpu_s = 1e-6 * sum_of(times.tick_cpu), arm_s = 1e-6 * sum_of(times.arm_cpu);
    const double ctl_s = 1e-6 * sum_of(times.controller_cpu);
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
    const cerebellar::CerebellumEngine& net = *controller.network();
    const cerebellar::LayerSpikes& spikes = net.total_spikes();
    const auto per_s = [&](std::uint64_t n) { return static_cast<double>(n) / simulated_s; };
    const auto* fast = controller.fast_network();
    const std::uint64_t deferred = fast != nullptr ? fast->ltd_stats().deferred_updates : 0;
    const std::uint64_t max_wait = fast != nullptr ? fast->ltd_stats().max_delay_steps : 0;
    const double mae_first = results.empty() ? 0.0 : results.front().mae_rad;
    const double mae_last = results.empty() ? 0.0 : results.back().mae_rad;
    const char* engine = net.kind() == cerebellar::EngineKind::kFast ? "fast" : "reference";

    if (options.json) {
      JsonWriter j;
      j.begin_object().field("what", "Simbody arm + cerebellar controller, lockstep, " + task.name + " task");
      j.field("rt_factor", simulated_s / cpu_s).field("rt_factor_wall", simulated_s / wall_s);
      j.field("rt_factor_controller", simulated_s / ctl_s).field("rt_factor_arm", simulated_s / arm_s);
      j.field("rt_factor_process_cpu", simulated_s / process_cpu_s).field("pipelined", controller.pipelined());
      j.field("tick_us_p50", cpu.p50).field("tick_us_p99", cpu.p99).field("tick_us_p999", cpu.p999);
      j.field("tick_us_max", cpu.max).field("clock", "CLOCK_THREAD_CPUTIME_ID");
      j.key("tick_wall_us").begin_object().field("p50", wall.p50).field("p99", wall.p99).field("p999", wall.p999);
      j.field("max", wall.max).end_object();
      j.key("split_cpu_us").begin_object();
      j.field("arm_mean", arm_cpu.mean).field("arm_p50", arm_cpu.p50).field("arm_p999", arm_cpu.p999);
      j.field("controller_mean", ctl_cpu.mean).field("controller_p50", ctl_cpu.p50);
      j.field("controller_p999", ctl_cpu.p999).field("arm_share", arm_s / cpu_s).end_object();
      j.field("peak_rss_mb", peak_rss_mb).field("build_s", build_s);
      j.key("spikes_per_s").begin_object().field("mf", per_s(spikes.mf)).field("gc", per_s(spikes.gc));
      j.field("pc", per_s(spikes.pc)).field("dcn", per_s(spikes.dcn)).field("cf", per_s(spikes.cf)).end_object();
      j.field("ltd_deferred_updates", deferred).field("ltd_max_delay_steps", max_wait);
      j.field("trials_scored", static_cast<std::uint64_t>(results.size()));
      j.field("mae_first_rad", mae_first).field("mae_last_rad", mae_last);
      j.key("config").begin_object().field("task", task_file).field("engine", engine);
      j.field("simulated_s", simulated_s).field("ticks", static_cast<std::uint64_t>(times.count));
      j.field("period_s", task.sample_period_s).end_object();
      j.end_object();
      std::fputs(j.str().c_str(), stdout);
    } else {
      std::printf("arm + cerebellar controller (%s engine%s), lockstep, %s task: %.2f s simulated (%zu ticks)\n", engine,
                  controller.pipelined() ? ", network stepped on a second core" : ", one thread", task.name.c_str(),
                  simulated_s, times.count);
      std::printf("  real-time factor %.1f (loop thread CPU), %.1f (wall), %.1f (all threads' CPU); "
                  "controller's update alone %.1f, arm alone %.1f\n",
                  simulated_s / cpu_s, simulated_s / wall_s, simulated_s / process_cpu_s, simulated_s / ctl_s,
                  simulated_s / arm_s);
      std::printf("  tick CPU us: p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f   (wall: p50 %.1f p99 %.1f p99.9 %.1f max %.1f)\n",
                  cpu.p50, cpu.p99, cpu.p999, cpu.max, wall.p50, wall.p99, wall.p999, wall.max);
      std::printf("  split, CPU us per tick: arm mean %.1f (p50 %.1f, p99.9 %.1f), controller mean %.1f (p50 %.1f, "
                  "p99.9 %.1f); arm %.0f %% of the tick\n",
                  arm_cpu.mean, arm_cpu.p50, arm_cpu.p999, ctl_cpu.mean, ctl_cpu.p50, ctl_cpu.p999, 100.0 * arm_s / cpu_s);
      std::printf("  peak RSS %.1f MB; controller built in %.3f s\n", peak_rss_mb, build_s);
      std::printf("  spikes/s: mf %.0f  gc %.0f  pc %.0f  dcn %.0f  cf %.0f;  LTD deferred %llu updates (longest wait "
                  "%llu steps)\n",
                  per_s(spikes.mf), per_s(spikes.gc), per_s(spikes.pc), per_s(spikes.dcn), per_s(spikes.cf),
                  static_cast<unsigned long long>(deferred), static_cast<unsigned long long>(max_wait));
      std::printf("  MAE first trial %.4f rad, last %.4f rad (%zu whole trials)\n", mae_first, mae_last, results.size());
    }
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return 0;
}

}  // namespace purkinje::app
