#include "experiment/stage_check.hpp"

#include <memory>

#include "purkinje/types/error.hpp"
#include "run/controller_factory.hpp"
#include "run/memory_watchdog.hpp"
#include "trial/in_process_arm.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {

StageCheck check_stage_controller(const TaskConfig& task, const std::string& controller) {
  if (!have_simulator()) return {};
  const Trajectory trajectory = make_trajectory(task.position_path, task.velocity_path, task.sample_period_s,
                                                task.samples_per_trial, task.segments, task.arm.joints.size());
  const std::unique_ptr<InProcessArm> arm = make_in_process_arm(task.arm);
  const ControllerFactory factory(task, base_controller_config(arm->hardware(), task, trajectory));
  const std::uint64_t before = resident_bytes();
  const LoadedController configured = factory.make(controller.empty() ? task.controller : controller);
  const std::uint64_t after = resident_bytes();
  return {true, after > before ? after - before : 0};
}

}  // namespace purkinje::app
