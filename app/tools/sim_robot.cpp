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

int sim_robot(const SimRobotOptions& options) {
  DdsFile dds;
  sim::ArmConfig arm_config;
  try {
    dds = load_dds_file(options.dds_file);
    arm_config = load_arm_config(options.arm_file);
  } catch (const ConfigError& e) {
    return fail(2, e.what());
  }
  if (arm_config.joints != dds.dds.joint_names)
    return fail(2, options.dds_file + ": joint_names: expected the arm's joints (" + options.arm_file +
                       "), in its order");
  // Baxter's compensation is the robot's, switched by the suppression topic: added below.
  arm_config.gravity_compensation_in_torque_mode = false;
  GravityCompensationSwitch gravity(dds.sim_robot.gravity_compensation.value_or(true));
  arm_config.control_period_s = 1.0 / dds.sim_robot.rate_hz;
  // A state every `state_every` steps: Baxter publishes about 100 Hz while it steps at 1 kHz.
  const auto state_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(dds.sim_robot.rate_hz / dds.dds.state_rate_hz)));

  std::unique_ptr<sim::SimbodyArm> arm;
  try {
    arm = std::make_unique<sim::SimbodyArm>(arm_config);
  } catch (const std::exception& e) {
    return fail(2, options.arm_file + ": " + e.what());
  }
  JointVector start{};
  std::copy(arm_config.initial_position_rad.begin(), arm_config.initial_position_rad.end(), start.begin());
  arm->reset(start);

  const std::string uri = apply_cyclonedds_uri(dds);
  // Cyclone's threads inherit the creating thread's policy: SCHED_FIFO just below the
  // stepping loop, so a loaded machine delays neither commands nor states.
  RtOptions rt_options;
  rt_options.enabled = options.realtime;
  RtOptions dds_threads = rt_options;
  dds_threads.priority -= 10;
  std::vector<std::string> rt_warnings = apply_rt_options(dds_threads).warnings;
  std::unique_ptr<hal::DdsRobotEndpoint> endpoint;
  try {
    endpoint = std::make_unique<hal::DdsRobotEndpoint>(dds.dds);
  } catch (const std::exception& e) {
    return fail(1, options.dds_file + ": " + e.what());
  }

  if (rt_warnings.empty()) rt_warnings = apply_rt_options(rt_options).warnings;
  for (const std::string& w : rt_warnings) std::fprintf(stderr, "purkinje: warning: %s\n", w.c_str());

  g_stop = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  struct sigaction previous_int {}, previous_term {};
  sigaction(SIGINT, &sa, &previous_int);
  sigaction(SIGTERM, &sa, &previous_term);

  std::fprintf(stderr,
               "purkinje: sim-robot: domain %u (%s), %s -> %s, %.0f Hz, state %.0f Hz (%zu joints), command timeout "
               "%.3g s, gravity compensation %s, cyclone %s\n",
               dds.dds.domain_id, dds.domain_source.c_str(), dds.dds.state_topic.c_str(), dds.dds.command_topic.c_str(),
               dds.sim_robot.rate_hz, dds.sim_robot.rate_hz / static_cast<double>(state_every),
               dds.sim_robot.published_joints.empty() ? dds.dds.joint_names.size() : dds.sim_robot.published_joints.size(),
               dds.sim_robot.command_timeout_s, dds.sim_robot.gravity_compensation.value_or(true) ? "on (Baxter's)" : "off",
               uri.empty() ? "defaults" : uri.c_str());
  const auto publish_state = [&](const JointState& s) {
    endpoint->publish(robot_state_message(s, dds.dds.joint_names, dds.sim_robot.published_joints, realtime_s()));
  };

  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / dds.sim_robot.rate_hz));
  const auto end_ticks = static_cast<std::uint64_t>(std::llround(options.seconds * dds.sim_robot.rate_hz));
  // Later than this many periods, the robot resynchronises instead of stepping to catch up.
  constexpr std::int64_t kMaxCatchUpPeriods = 10;

  JointState state;
  arm->read(state);
  JointCommand command = hold_at(state);
  bool commanded = false;  // a command is in force (not the robot's own hold)
  std::chrono::steady_clock::time_point last_command;
  const auto timeout = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(dds.sim_robot.command_timeout_s));
  std::uint64_t seen = 0, received = 0, rejected = 0, timeouts = 0, overruns = 0, ticks = 0, since_state = 0;
  int code = 0;
  try {
    publish_state(state);
    std::int64_t deadline_ns = monotonic_ns();
    while (g_stop == 0 && (end_ticks == 0 || ticks < end_ticks)) {
      deadline_ns += period_ns;
      sleep_until_ns(deadline_ns);
      if (g_stop != 0) break;

      hal::ReceivedCommand in;
      if (endpoint->latest_command(in) && in.count != seen) {
        received += in.count - seen;
        seen = in.count;
        if (const std::optional<JointCommand> c = to_joint_command(in.message, dds.dds)) {
          command = *c;
          commanded = true;
          last_command = in.received;
        } else {
          ++rejected;
        }
      }
      if (commanded && std::chrono::steady_clock::now() - last_command > timeout) {
        command = hold_at(state);
        commanded = false;
        ++timeouts;
        std::fprintf(stderr, "purkinje: sim-robot: no command for %.3g s: holding position\n",
                     dds.sim_robot.command_timeout_s);
      }
      // Robot time runs with the wall clock: missed periods are stepped with the same command.
      const std::int64_t now_ns = monotonic_ns();
      std::int64_t steps = 1 + std::max<std::int64_t>(0, (now_ns - deadline_ns) / period_ns);
      if (steps > 1) ++overruns;
      if (steps > kMaxCatchUpPeriods) {
        steps = 1;
        deadline_ns = now_ns;
      } else {
        deadline_ns += (steps - 1) * period_ns;
      }
      bool changed = false;
      const bool compensate = gravity.update(endpoint->gravity_suppressed(GravityCompensationSwitch::kWindowS), changed);
      if (changed)
        std::fprintf(stderr, "purkinje: sim-robot: gravity compensation %s\n",
                     compensate ? "back on (no suppression for 0.2 s)" : "suppressed");
      for (std::int64_t s = 0; s < steps; ++s) {
        JointCommand applied = command;
        if (compensate && applied.mode == CommandMode::kTorque) {
          const JointVector hold = arm->model().holding_torque_nm(state.position_rad);
          for (std::size_t j = 0; j < applied.dof; ++j) applied.torque_nm[j] += hold[j];
        }
        const Status written = arm->write(applied);
        if (!written) throw SimulationError(std::string("simulated arm: ") + written.message);
        ++ticks;
        if (s + 1 < steps) arm->read(state);
      }
      arm->read(state);
      since_state += static_cast<std::uint64_t>(steps);
      if (since_state >= state_every) {
        publish_state(state);
        since_state = 0;
      }
    }
  } catch (const std::exception& e) {
    code = fail(1, std::string("sim-robot: ") + e.what());
  }
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  std::fprintf(stderr,
               "purkinje: sim-robot: %.1f s simulated, %llu commands (%llu rejected), %llu command timeouts, "
               "%llu overruns, %llu gravity suppressions\n",
               static_cast<double>(ticks) / dds.sim_robot.rate_hz, static_cast<unsigned long long>(received),
               static_cast<unsigned long long>(rejected), static_cast<unsigned long long>(timeouts),
               static_cast<unsigned long long>(overruns), static_cast<unsigned long long>(gravity.suppressions()));
  return code;
}

}  // namespace purkinje::app
