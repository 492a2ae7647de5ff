#include "run/run_hardware.hpp"

#include <cstdio>

#include "config/error_context.hpp"
#include "purkinje/services/rt_setup.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::app {

namespace {

constexpr int kDdsThreadsBelowLoop = 10;  // SCHED_FIFO priority steps

RunHardware open_simulated_arm(const RunInput& in) {
  RunHardware hw;
  hw.kind = "sim";
  hw.arm = naming_file<SimulationError>(in.task.arm_file, [&] { return make_in_process_arm(in.task.arm); });
  if (hw.arm->hardware().dof() != in.trajectory.dof)
    throw ConfigError(in.task.arm_file + ": joints: expected " + std::to_string(in.trajectory.dof) +
                      " joints (the trajectory's columns), got " + std::to_string(hw.arm->hardware().dof()));
  hw.arm->reset(in.start().position_rad);
  hw.hardware = &hw.arm->hardware();
  const InProcessArm* arm = hw.arm.get();
  hw.fk = [arm](const JointVector& q) { return arm->end_effector_position_m(q); };
  return hw;
}

RunHardware open_dds_robot(const RunInput& in) {
  RunHardware hw;
  hw.kind = "dds";
  hw.dds_file = load_dds_file(in.options.dds_file);
  const TaskConfig& task = in.task;
  fit_to_loop(hw.dds_file, 1.0 / task.sample_period_s, task.arm.gravity_compensation_in_torque_mode);
  if (!task.perturbations.empty())
    throw ConfigError(task.perturbations.front().origin +
                      ": perturbations: expected none with --hal dds (they act on the simulated arm; "
                      "run them with --hal sim)");
  if (hw.dds_file.dds.joint_names.size() != in.trajectory.dof)
    throw ConfigError(hw.dds_file.file + ": joint_names: expected " + std::to_string(in.trajectory.dof) +
                      " joints (the trajectory's columns), got " + std::to_string(hw.dds_file.dds.joint_names.size()));
  hw.fk = naming_file<UrdfError>(task.arm_file, [&] { return make_forward_kinematics(task.arm); });
  hw.cyclonedds_uri = apply_cyclonedds_uri(hw.dds_file);
  // The backend's and Cyclone's threads inherit the creating thread's policy: with --realtime
  // they run SCHED_FIFO just below the loop, so a loaded machine delays neither the state's
  // arrival nor the command's departure.
  if (in.options.realtime) {
    RtOptions dds_threads;
    dds_threads.enabled = true;
    dds_threads.priority -= kDdsThreadsBelowLoop;
    apply_rt_options(dds_threads);
  }
  hw.dds = naming_file<DdsError>(hw.dds_file.file, [&] { return std::make_unique<hal::DdsHardware>(hw.dds_file.dds); });
  hw.hardware = hw.dds.get();
  if (!hw.hardware->supports(CommandMode::kPosition)) {
    // Unsuppressed, a Baxter adds its own gravity compensation to every torque command.
    const bool robot_compensates = !hw.dds_file.dds.suppress_gravity_compensation;
    hw.torque_hold =
        naming_file<UrdfError>(task.arm_file, [&] { return make_gravity_hold(task.arm, robot_compensates); });
    if (hw.torque_hold == nullptr)
      std::fprintf(stderr, "purkinje: warning: %s offers no position mode and this build has no arm model: the "
                   "loop's hold is zero torque, so the robot needs its own command-timeout hold\n",
                   hw.dds_file.file.c_str());
  }
  return hw;
}

}  // namespace

RunHardware open_hardware(const RunInput& input) {
  return input.options.hal == "dds" ? open_dds_robot(input) : open_simulated_arm(input);
}

RunHardware given_hardware(HardwareInterface& hardware) {
  RunHardware hw;
  hw.kind = hardware.name();
  hw.hardware = &hardware;
  return hw;
}

}  // namespace purkinje::app
