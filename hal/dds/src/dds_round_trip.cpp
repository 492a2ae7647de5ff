#include "purkinje/hal/dds_round_trip.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <functional>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "purkinje/hal/dds_hardware.hpp"
#include "purkinje/hal/dds_robot_endpoint.hpp"
#include "purkinje/types/error.hpp"
#include "purkinje/types/percentile.hpp"

namespace purkinje::hal {
namespace {

using Clock = std::chrono::steady_clock;

// Controller side: answers each fresh state with a position command that echoes it.
void answer_states(const DdsConfig& config, const std::function<bool()>& keep_going) {
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  DdsHardware hardware(config);
  JointState state;
  JointCommand command;
  command.mode = CommandMode::kPosition;
  command.dof = hardware.dof();
  double last_stamp_s = -std::numeric_limits<double>::infinity();
  const timespec poll{0, 20'000};
  while (keep_going()) {
    if (hardware.read(state) && state.stamp_s != last_stamp_s) {
      last_stamp_s = state.stamp_s;
      command.position_rad = state.position_rad;
      hardware.write(command);
    }
    nanosleep(&poll, nullptr);
  }
}

JointState numbered_state(std::size_t dof, std::uint64_t number, double period_s) {
  JointState state;
  state.dof = dof;
  state.stamp_s = static_cast<double>(number) * period_s;
  state.position_rad[0] = static_cast<double>(number);
  return state;
}

// Waits for the answer to state `number`; older answers still in flight are skipped.
bool await_answer(const DdsRobotEndpoint& robot, std::uint64_t number, Clock::time_point deadline,
                  std::uint64_t& seen, ReceivedCommand& answer) {
  for (;;) {
    const double left_s = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left_s <= 0.0 || !robot.wait_for_command(seen, left_s, answer)) return false;
    seen = answer.count;
    if (!answer.message.command.empty() && answer.message.command[0] == static_cast<double>(number)) return true;
  }
}

RoundTripResult run_robot(const DdsConfig& config, const RoundTripOptions& options) {
  DdsRobotEndpoint robot(config);
  if (!robot.wait_for_peer(10.0)) throw DdsError("dds round trip: no controller side matched within 10 s");
  const std::size_t dof = config.joint_names.size();
  std::uint64_t number = 0;
  std::uint64_t seen = 0;
  ReceivedCommand answer;
  // Discovery is complete on both sides once the first state is answered.
  const auto warm_up_end = Clock::now() + std::chrono::seconds(10);
  bool answered = false;
  while (!answered && Clock::now() < warm_up_end) {
    robot.publish(numbered_state(dof, ++number, options.period_s));
    answered = await_answer(robot, number, Clock::now() + std::chrono::milliseconds(50), seen, answer);
  }
  if (!answered) throw DdsError("dds round trip: the controller side never answered");

  std::vector<double> round_trip_us;
  round_trip_us.reserve(options.samples);
  RoundTripResult result;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.period_s));
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.timeout_s));
  auto next = Clock::now();
  for (std::size_t i = 0; i < options.samples; ++i) {
    std::this_thread::sleep_until(next);
    next += period;
    ++number;
    const auto sent = Clock::now();
    robot.publish(numbered_state(dof, number, options.period_s));
    if (await_answer(robot, number, sent + timeout, seen, answer))
      round_trip_us.push_back(std::chrono::duration<double, std::micro>(answer.received - sent).count());
    else
      ++result.lost;
  }
  std::sort(round_trip_us.begin(), round_trip_us.end());
  result.samples = round_trip_us.size();
  if (!round_trip_us.empty()) {
    result.p50_us = percentile_of_sorted(round_trip_us, 0.50);
    result.p99_us = percentile_of_sorted(round_trip_us, 0.99);
    result.max_us = round_trip_us.back();
  }
  return result;
}

RoundTripResult in_one_process(const DdsConfig& config, const RoundTripOptions& options) {
  std::atomic<bool> running{true};
  // The controller side's failure (e.g. a topic DDS Security does not allow) is the cause: it
  // goes to the caller instead of the robot side's "no controller matched".
  std::exception_ptr controller_error;
  std::thread controller([&] {
    try {
      answer_states(config, [&] { return running.load(std::memory_order_relaxed); });
    } catch (...) {
      controller_error = std::current_exception();
    }
  });
  try {
    RoundTripResult result = run_robot(config, options);
    running = false;
    controller.join();
    if (controller_error) std::rethrow_exception(controller_error);
    return result;
  } catch (...) {
    running = false;
    if (controller.joinable()) controller.join();
    if (controller_error) std::rethrow_exception(controller_error);
    throw;
  }
}

RoundTripResult in_two_processes(const DdsConfig& config, const RoundTripOptions& options) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw ResourceError("dds round trip: pipe failed");
  const pid_t child = fork();
  if (child < 0) throw ResourceError("dds round trip: fork failed");
  if (child == 0) {
    // The controller side runs until the parent closes its end of the pipe.
    close(pipe_fds[1]);
    fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);
    int code = 0;
    try {
      answer_states(config, [fd = pipe_fds[0]] {
        char byte;
        return ::read(fd, &byte, 1) != 0;  // EOF: the parent is done
      });
    } catch (...) {
      code = 1;
    }
    _exit(code);
  }
  close(pipe_fds[0]);
  auto finish = [&] {
    close(pipe_fds[1]);
    int status = 0;
    waitpid(child, &status, 0);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  };
  RoundTripResult result;
  try {
    result = run_robot(config, options);
  } catch (...) {
    finish();
    throw;
  }
  if (!finish()) throw DdsError("dds round trip: the controller process failed");
  return result;
}

}  // namespace

RoundTripResult measure_round_trip(const DdsConfig& config, const RoundTripOptions& options) {
  validate(config);
  if (options.samples == 0) throw ConfigError("dds round trip: samples: expected at least 1, got 0");
  return options.separate_process ? in_two_processes(config, options) : in_one_process(config, options);
}

}  // namespace purkinje::hal
