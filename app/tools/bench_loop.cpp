#include "tools/bench_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <vector>

#include "config/config_paths.hpp"
#include "config/error_context.hpp"
#include "config/exit_code.hpp"
#include "config/task_config.hpp"
#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "purkinje/types/error.hpp"
#include "purkinje/types/error.hpp"
#include "run/controller_factory.hpp"
#include "run/json_writer.hpp"
#include "tools/process_memory.hpp"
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

// The task, its trajectory, the arm at the start pose and the cerebellum, configured as a run would.
struct LoopBench {
  std::string task_file;
  TaskConfig task;
  Trajectory trajectory;
  std::uint64_t ticks = 0;
  std::uint64_t trials = 0;
  std::vector<std::uint32_t> segments;
  std::unique_ptr<InProcessArm> arm;
  cerebellar::CerebellarController controller;
  double build_s = 0.0;
};

// Throws ConfigError (the task), or the arm's or controller's error naming the task file.
void set_up(LoopBench& b, const BenchLoopOptions& options) {
  b.task = load_task(b.task_file);
  TaskConfig& task = b.task;
  b.trajectory = make_trajectory(task.position_path, task.velocity_path, task.sample_period_s, task.samples_per_trial,
                                 task.segments, task.arm.joints.size());
  b.ticks = static_cast<std::uint64_t>(std::llround(options.seconds / task.sample_period_s));
  b.trials = std::max<std::uint64_t>(1, (b.ticks + task.samples_per_trial - 1) / task.samples_per_trial);
  b.segments = trial_segments(task.order, task.segments, b.trials, task.seed);
  const JointReference& start = b.trajectory.sample(b.segments.front(), 0);
  task.arm.initial_position_rad.assign(start.position_rad.begin(), start.position_rad.begin() + b.trajectory.dof);
  naming_file<SimulationError>(b.task_file, [&] {
    b.arm = make_in_process_arm(task.arm);
    b.arm->reset(start.position_rad);
    // The run's configuration of the controller: the arm and task part, the task's parameters.
    ControllerConfig config = base_controller_config(b.arm->hardware(), task, b.trajectory);
    config.params = task.parameters_for("cerebellar");
    if (!options.pipeline.empty()) config.params.set_text("pipeline", options.pipeline);
    const double t0 = now_us(CLOCK_MONOTONIC);
    b.controller.configure(config);
    b.build_s = 1e-6 * (now_us(CLOCK_MONOTONIC) - t0);
  });
}

struct LoopBenchRun {
  explicit LoopBenchRun(std::uint64_t ticks) : times(ticks) {}
  TickTimes times;
  std::vector<TrialResult> results;  // the whole trials'
  double wall_s = 0.0;
  double process_cpu_s = 0.0;        // every thread's: with `pipeline`, the loop thread's is not all
};

// The trials in the lockstep loop, each tick timed; throws LoopError when the loop stops.
LoopBenchRun run_bench(LoopBench& b) {
  const TaskConfig& task = b.task;
  LoopBenchRun r(b.ticks);
  TimedArm timed_arm(b.arm->hardware(), r.times);
  TimedController timed_controller(b.controller, r.times);
  LoopConfig loop_config;
  loop_config.rate_hz = 1.0 / task.sample_period_s;
  loop_config.clock = ClockMode::kLockstep;
  ControlLoop loop(timed_arm, loop_config);
  TrialReference reference(b.trajectory, b.segments);
  const auto delay_samples = static_cast<std::size_t>(std::lround(task.aligned_delay_s / task.sample_period_s));
  TrialMetrics metrics(kMaeJoints, delay_samples, task.samples_per_trial);
  MetricsObserver observer(metrics, b.arm.get());
  loop.set_command_guard({task.max_torque_rate_nm_s, true});
  const Status attached = loop.set_controller(&timed_controller);
  if (!attached) throw LoopError(attached.message);
  loop.set_reference(&reference);
  loop.set_observer(&observer);
  TrialPerturbations previous;
  const double wall0 = now_us(CLOCK_MONOTONIC), process0 = now_us(CLOCK_PROCESS_CPUTIME_ID);
  for (std::uint64_t trial = 0; trial < b.trials; ++trial) {
    const TrialPerturbations now = task.perturbations_for(trial);
    b.arm->begin_trial(now, trial == 0 ? nullptr : &previous);
    previous = now;
    reference.begin_trial(trial, loop.ticks_done());
    metrics.begin_trial();
    const std::uint64_t n = std::min<std::uint64_t>(task.samples_per_trial, b.ticks - loop.ticks_done());
    const Status status = loop.run_ticks(n);
    if (!status) throw LoopError("trial " + std::to_string(trial) + ": " + status.message);
    if (n == task.samples_per_trial) r.results.push_back(metrics.result());
  }
  r.wall_s = 1e-6 * (now_us(CLOCK_MONOTONIC) - wall0);
  r.process_cpu_s = 1e-6 * (now_us(CLOCK_PROCESS_CPUTIME_ID) - process0);
  return r;
}

// What the bench reports, from the ticks' times and the network's counters.
struct LoopBenchFigures {
  double simulated_s = 0.0, cpu_s = 0.0, arm_s = 0.0, ctl_s = 0.0, peak_rss_mb = 0.0;
  Percentiles cpu, wall, arm_cpu, ctl_cpu;
  cerebellar::LayerSpikes spikes;
  double mae_first = 0.0, mae_last = 0.0;
  const char* engine = "fast";
  double per_s(std::uint64_t n) const { return static_cast<double>(n) / simulated_s; }
};

LoopBenchFigures figures_of(const LoopBench& b, const LoopBenchRun& r) {
  LoopBenchFigures f;
  f.simulated_s = static_cast<double>(r.times.count) * b.task.sample_period_s;
  f.cpu = summarise(r.times.tick_cpu);
  f.wall = summarise(r.times.tick_wall);
  f.arm_cpu = summarise(r.times.arm_cpu);
  f.ctl_cpu = summarise(r.times.controller_cpu);
  f.cpu_s = 1e-6 * sum_of(r.times.tick_cpu);
  f.arm_s = 1e-6 * sum_of(r.times.arm_cpu);
  f.ctl_s = 1e-6 * sum_of(r.times.controller_cpu);
  f.peak_rss_mb = process_memory().peak_mib;
  const cerebellar::CerebellumEngine& net = *b.controller.network();
  f.spikes = net.total_spikes();
  f.mae_first = r.results.empty() ? 0.0 : r.results.front().mae_rad;
  f.mae_last = r.results.empty() ? 0.0 : r.results.back().mae_rad;
  f.engine = net.kind() == cerebellar::EngineKind::kFast ? "fast" : "reference";
  return f;
}

void print_json(const LoopBench& b, const LoopBenchRun& r, const LoopBenchFigures& f) {
  const double s = f.simulated_s;
  JsonWriter j;
  j.begin_object().field("what", "Simbody arm + cerebellar controller, lockstep, " + b.task.name + " task");
  j.field("rt_factor", s / f.cpu_s).field("rt_factor_wall", s / r.wall_s);
  j.field("rt_factor_controller", s / f.ctl_s).field("rt_factor_arm", s / f.arm_s);
  j.field("rt_factor_process_cpu", s / r.process_cpu_s).field("pipelined", b.controller.pipelined());
  j.field("tick_us_p50", f.cpu.p50).field("tick_us_p99", f.cpu.p99).field("tick_us_p999", f.cpu.p999);
  j.field("tick_us_max", f.cpu.max).field("clock", "CLOCK_THREAD_CPUTIME_ID");
  j.key("tick_wall_us").begin_object().field("p50", f.wall.p50).field("p99", f.wall.p99).field("p999", f.wall.p999);
  j.field("max", f.wall.max).end_object();
  j.key("split_cpu_us").begin_object();
  j.field("arm_mean", f.arm_cpu.mean).field("arm_p50", f.arm_cpu.p50).field("arm_p999", f.arm_cpu.p999);
  j.field("controller_mean", f.ctl_cpu.mean).field("controller_p50", f.ctl_cpu.p50);
  j.field("controller_p999", f.ctl_cpu.p999).field("arm_share", f.arm_s / f.cpu_s).end_object();
  j.field("peak_rss_mb", f.peak_rss_mb).field("build_s", b.build_s);
  j.key("spikes_per_s").begin_object().field("mf", f.per_s(f.spikes.mf)).field("gc", f.per_s(f.spikes.gc));
  j.field("pc", f.per_s(f.spikes.pc)).field("dcn", f.per_s(f.spikes.dcn)).field("cf", f.per_s(f.spikes.cf)).end_object();
  j.field("trials_scored", static_cast<std::uint64_t>(r.results.size()));
  j.field("mae_first_rad", f.mae_first).field("mae_last_rad", f.mae_last);
  j.key("config").begin_object().field("task", b.task_file).field("engine", f.engine);
  j.field("simulated_s", s).field("ticks", static_cast<std::uint64_t>(r.times.count));
  j.field("period_s", b.task.sample_period_s).end_object();
  j.end_object();
  std::fputs(j.str().c_str(), stdout);
}

void print_text(const LoopBench& b, const LoopBenchRun& r, const LoopBenchFigures& f) {
  const double s = f.simulated_s;
  std::printf("arm + cerebellar controller (%s engine%s), lockstep, %s task: %.2f s simulated (%zu ticks)\n", f.engine,
              b.controller.pipelined() ? ", network stepped on a second core" : ", one thread", b.task.name.c_str(), s,
              r.times.count);
  std::printf("  real-time factor %.1f (loop thread CPU), %.1f (wall), %.1f (all threads' CPU); "
              "controller's update alone %.1f, arm alone %.1f\n",
              s / f.cpu_s, s / r.wall_s, s / r.process_cpu_s, s / f.ctl_s, s / f.arm_s);
  std::printf("  tick CPU us: p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f   (wall: p50 %.1f p99 %.1f p99.9 %.1f max %.1f)\n",
              f.cpu.p50, f.cpu.p99, f.cpu.p999, f.cpu.max, f.wall.p50, f.wall.p99, f.wall.p999, f.wall.max);
  std::printf("  split, CPU us per tick: arm mean %.1f (p50 %.1f, p99.9 %.1f), controller mean %.1f (p50 %.1f, "
              "p99.9 %.1f); arm %.0f %% of the tick\n",
              f.arm_cpu.mean, f.arm_cpu.p50, f.arm_cpu.p999, f.ctl_cpu.mean, f.ctl_cpu.p50, f.ctl_cpu.p999,
              100.0 * f.arm_s / f.cpu_s);
  std::printf("  peak RSS %.1f MB; controller built in %.3f s\n", f.peak_rss_mb, b.build_s);
  std::printf("  spikes/s: mf %.0f  gc %.0f  pc %.0f  dcn %.0f  cf %.0f\n", f.per_s(f.spikes.mf),
              f.per_s(f.spikes.gc), f.per_s(f.spikes.pc), f.per_s(f.spikes.dcn), f.per_s(f.spikes.cf));
  std::printf("  MAE first trial %.4f rad, last %.4f rad (%zu whole trials)\n", f.mae_first, f.mae_last,
              r.results.size());
}

}  // namespace

int bench_loop(const BenchLoopOptions& options) {
  LoopBench b;
  b.task_file = options.task_file.empty() ? default_task_file() : options.task_file;
  try {
    set_up(b, options);
    const LoopBenchRun r = run_bench(b);
    const LoopBenchFigures f = figures_of(b, r);
    if (options.json)
      print_json(b, r, f);
    else
      print_text(b, r, f);
  } catch (const std::exception& e) {
    return report_error(e, "bench loop: ");
  }
  return 0;
}

}  // namespace purkinje::app
