#include "tools/sim_robot.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "config/arm_config_file.hpp"
#include "config/dds_config_file.hpp"
#include "purkinje/hal/dds_robot_endpoint.hpp"
#include "purkinje/services/rt_setup.hpp"
#include "purkinje/sim/simbody_arm.hpp"
#include "purkinje/types/error.hpp"
#include "tools/sim_robot_state.hpp"

namespace purkinje::app {

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "purkinje: %s\n", message.c_str());
  return code;
}

std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

// ROS stamps are wall-clock time: they keep growing when the robot restarts, so the
// controller side (which drops stamps not newer than the last) takes the new robot's state.
double realtime_s() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void sleep_until_ns(std::int64_t deadline_ns) {
  const timespec t{static_cast<time_t>(deadline_ns / 1'000'000'000), static_cast<long>(deadline_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR && g_stop == 0) {
  }
}

JointCommand hold_at(const JointState& state) {
  JointCommand hold;
  hold.mode = CommandMode::kPosition;
  hold.dof = state.dof;
  hold.position_rad = state.position_rad;
  return hold;
}

}  // namespace

std::optional<JointCommand> to_joint_command(const hal::JointCommandMessage& message, const hal::DdsConfig& config) {
  JointCommand out;
  if (message.mode == config.position_mode_id)
    out.mode = CommandMode::kPosition;
  else if (message.mode == config.torque_mode_id)
    out.mode = CommandMode::kTorque;
  else
    return std::nullopt;
  if (std::find(config.modes.begin(), config.modes.end(), out.mode) == config.modes.end()) return std::nullopt;
  if (message.command.size() != message.names.size()) return std::nullopt;
  out.dof = config.joint_names.size();
  JointVector& values = out.mode == CommandMode::kTorque ? out.torque_nm : out.position_rad;
  for (std::size_t j = 0; j < out.dof; ++j) {
    const auto at = std::find(message.names.begin(), message.names.end(), config.joint_names[j]);
    if (at == message.names.end()) return std::nullopt;
    const double v = message.command[static_cast<std::size_t>(at - message.names.begin())];
    if (!std::isfinite(v)) return std::nullopt;
    values[j] = v;
  }
  return out;
}

namespace {

// The robot's parts, opened in the order a robot needs them; an exit code when one fails.
struct SimRobotParts {
  DdsFile dds;
  sim::ArmConfig arm_config;
  std::unique_ptr<sim::SimbodyArm> arm;
  std::unique_ptr<hal::DdsRobotEndpoint> endpoint;
  std::string uri;                // the Cyclone configuration in effect
  std::uint64_t state_every = 1;  // a state every N steps
};

int open_arm(const SimRobotOptions& options, SimRobotParts& p) {
  try {
    p.dds = load_dds_file(options.dds_file);
    p.arm_config = load_arm_config(options.arm_file);
  } catch (const ConfigError& e) {
    return fail(2, e.what());
  }
  if (p.arm_config.joints != p.dds.dds.joint_names)
    return fail(2, options.dds_file + ": joint_names: expected the arm's joints (" + options.arm_file +
                       "), in its order");
  // Baxter's compensation is the robot's, switched by the suppression topic: added per step.
  p.arm_config.gravity_compensation_in_torque_mode = false;
  p.arm_config.control_period_s = 1.0 / p.dds.sim_robot.rate_hz;
  // A state every `state_every` steps: Baxter publishes about 100 Hz while it steps at 1 kHz.
  p.state_every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(p.dds.sim_robot.rate_hz / p.dds.dds.state_rate_hz)));
  try {
    p.arm = std::make_unique<sim::SimbodyArm>(p.arm_config);
  } catch (const std::exception& e) {
    return fail(2, options.arm_file + ": " + e.what());
  }
  JointVector start{};
  std::copy(p.arm_config.initial_position_rad.begin(), p.arm_config.initial_position_rad.end(), start.begin());
  p.arm->reset(start);
  return 0;
}

int open_endpoint(const SimRobotOptions& options, SimRobotParts& p) {
  p.uri = apply_cyclonedds_uri(p.dds);
  // Cyclone's threads inherit the creating thread's policy: SCHED_FIFO just below the
  // stepping loop, so a loaded machine delays neither commands nor states.
  RtOptions rt_options;
  rt_options.enabled = options.realtime;
  RtOptions dds_threads = rt_options;
  dds_threads.priority -= 10;
  std::vector<std::string> rt_warnings = apply_rt_options(dds_threads).warnings;
  try {
    p.endpoint = std::make_unique<hal::DdsRobotEndpoint>(p.dds.dds);
  } catch (const std::exception& e) {
    return fail(1, options.dds_file + ": " + e.what());
  }
  if (rt_warnings.empty()) rt_warnings = apply_rt_options(rt_options).warnings;
  for (const std::string& w : rt_warnings) std::fprintf(stderr, "purkinje: warning: %s\n", w.c_str());
  return 0;
}

// SIGINT and SIGTERM stop the stepping loop while it lives; the previous handlers come back after.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &previous_int_);
    sigaction(SIGTERM, &sa, &previous_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// The robot's stepping loop at its rate with the wall clock: the latest command in force (its
// own position hold when none came within the timeout), Baxter's gravity compensation on
// torque commands, the state every `state_every` steps.
class SimRobotLoop {
 public:
  explicit SimRobotLoop(SimRobotParts& p)
      : p_(p),
        gravity_(p.dds.sim_robot.gravity_compensation.value_or(true)),
        period_ns_(static_cast<std::int64_t>(std::llround(1e9 / p.dds.sim_robot.rate_hz))),
        timeout_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(p.dds.sim_robot.command_timeout_s))) {
    p_.arm->read(state_);
    command_ = hold_at(state_);
  }

  // Until a stop signal or `end_ticks` steps (0: no end). Throws SimulationError.
  void run(std::uint64_t end_ticks) {
    publish_state();
    std::int64_t deadline_ns = monotonic_ns();
    while (g_stop == 0 && (end_ticks == 0 || ticks_ < end_ticks)) {
      deadline_ns += period_ns_;
      sleep_until_ns(deadline_ns);
      if (g_stop != 0) break;
      take_command();
      step(steps_due(deadline_ns));
    }
  }

  void print_totals() const {
    std::fprintf(stderr,
                 "purkinje: sim-robot: %.1f s simulated, %llu commands (%llu rejected), %llu command timeouts, "
                 "%llu overruns, %llu gravity suppressions\n",
                 static_cast<double>(ticks_) / p_.dds.sim_robot.rate_hz, static_cast<unsigned long long>(received_),
                 static_cast<unsigned long long>(rejected_), static_cast<unsigned long long>(timeouts_),
                 static_cast<unsigned long long>(overruns_), static_cast<unsigned long long>(gravity_.suppressions()));
  }

 private:
  // Later than this many periods, the robot resynchronises instead of stepping to catch up.
  static constexpr std::int64_t kMaxCatchUpPeriods = 10;

  void publish_state() {
    p_.endpoint->publish(
        robot_state_message(state_, p_.dds.dds.joint_names, p_.dds.sim_robot.published_joints, realtime_s()));
  }

  void take_command() {
    hal::ReceivedCommand in;
    if (p_.endpoint->latest_command(in) && in.count != seen_) {
      received_ += in.count - seen_;
      seen_ = in.count;
      if (const std::optional<JointCommand> c = to_joint_command(in.message, p_.dds.dds)) {
        command_ = *c;
        commanded_ = true;
        last_command_ = in.received;
      } else {
        ++rejected_;
      }
    }
    if (commanded_ && std::chrono::steady_clock::now() - last_command_ > timeout_) {
      command_ = hold_at(state_);
      commanded_ = false;
      ++timeouts_;
      std::fprintf(stderr, "purkinje: sim-robot: no command for %.3g s: holding position\n",
                   p_.dds.sim_robot.command_timeout_s);
    }
  }

  // Robot time runs with the wall clock: missed periods are stepped with the same command.
  std::int64_t steps_due(std::int64_t& deadline_ns) {
    const std::int64_t now_ns = monotonic_ns();
    std::int64_t steps = 1 + std::max<std::int64_t>(0, (now_ns - deadline_ns) / period_ns_);
    if (steps > 1) ++overruns_;
    if (steps > kMaxCatchUpPeriods) {
      steps = 1;
      deadline_ns = now_ns;
    } else {
      deadline_ns += (steps - 1) * period_ns_;
    }
    return steps;
  }

  void step(std::int64_t steps) {
    bool changed = false;
    const bool compensate = gravity_.update(p_.endpoint->gravity_suppressed(GravityCompensationSwitch::kWindowS), changed);
    if (changed)
      std::fprintf(stderr, "purkinje: sim-robot: gravity compensation %s\n",
                   compensate ? "back on (no suppression for 0.2 s)" : "suppressed");
    for (std::int64_t s = 0; s < steps; ++s) {
      JointCommand applied = command_;
      if (compensate && applied.mode == CommandMode::kTorque) {
        const JointVector hold = p_.arm->model().holding_torque_nm(state_.position_rad);
        for (std::size_t j = 0; j < applied.dof; ++j) applied.torque_nm[j] += hold[j];
      }
      const Status written = p_.arm->write(applied);
      if (!written) throw SimulationError(std::string("simulated arm: ") + written.message);
      ++ticks_;
      if (s + 1 < steps) p_.arm->read(state_);
    }
    p_.arm->read(state_);
    since_state_ += static_cast<std::uint64_t>(steps);
    if (since_state_ >= p_.state_every) {
      publish_state();
      since_state_ = 0;
    }
  }

  SimRobotParts& p_;
  GravityCompensationSwitch gravity_;
  std::int64_t period_ns_;
  std::chrono::steady_clock::duration timeout_;
  JointState state_;
  JointCommand command_;
  bool commanded_ = false;  // a command is in force (not the robot's own hold)
  std::chrono::steady_clock::time_point last_command_;
  std::uint64_t seen_ = 0, received_ = 0, rejected_ = 0, timeouts_ = 0, overruns_ = 0, ticks_ = 0, since_state_ = 0;
};

void print_banner(const SimRobotParts& p) {
  const DdsFile& dds = p.dds;
  std::fprintf(stderr,
               "purkinje: sim-robot: domain %u (%s), %s -> %s, %.0f Hz, state %.0f Hz (%zu joints), command timeout "
               "%.3g s, gravity compensation %s, cyclone %s\n",
               dds.dds.domain_id, dds.domain_source.c_str(), dds.dds.state_topic.c_str(), dds.dds.command_topic.c_str(),
               dds.sim_robot.rate_hz, dds.sim_robot.rate_hz / static_cast<double>(p.state_every),
               dds.sim_robot.published_joints.empty() ? dds.dds.joint_names.size() : dds.sim_robot.published_joints.size(),
               dds.sim_robot.command_timeout_s, dds.sim_robot.gravity_compensation.value_or(true) ? "on (Baxter's)" : "off",
               p.uri.empty() ? "defaults" : p.uri.c_str());
}

}  // namespace

int sim_robot(const SimRobotOptions& options) {
  SimRobotParts parts;
  if (const int code = open_arm(options, parts)) return code;
  if (const int code = open_endpoint(options, parts)) return code;
  const StopSignals signals;
  print_banner(parts);
  SimRobotLoop loop(parts);
  int code = 0;
  try {
    loop.run(static_cast<std::uint64_t>(std::llround(options.seconds * parts.dds.sim_robot.rate_hz)));
  } catch (const std::exception& e) {
    code = fail(1, std::string("sim-robot: ") + e.what());
  }
  loop.print_totals();
  return code;
}

}  // namespace purkinje::app
