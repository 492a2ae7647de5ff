// The arm's end-effector position from its joint positions, after the URDF's chain: the run's
// end-effector path plot and the experiment's path figures and perturbation placement.
#pragma once

#include <array>
#include <functional>
#include <memory>

#include "purkinje/loop/torque_hold.hpp"
#include "purkinje/sim/arm_config.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::app {

using ForwardKinematics = std::function<std::array<double, 3>(const JointVector&)>;

// From the arm's URDF; empty (no end-effector plots) without the simulator. Throws on a bad URDF.
ForwardKinematics make_forward_kinematics(const sim::ArmConfig& config);

// Each joint's own inertia at a pose, M_jj(q) (kg m^2, the mass matrix's diagonal), and its URDF
// damping: what the position gain rule linearises a joint with. Empty without the simulator.
struct JointDynamics {
  std::function<JointVector(const JointVector&)> inertia_kgm2;
  JointVector damping_nms_per_rad{};
};
JointDynamics make_joint_dynamics(const sim::ArmConfig& config);

// How the loop holds this arm where it has only torque: a PD to the held pose (the `hold`
// controller's 30 N m/rad; damping ratio 0.7 on each joint's inertia at the initial pose), plus, unless the robot adds its own gravity compensation to torque commands, the holding
// torque at the measured pose (gravity, the assist spring, identified friction offsets),
// clipped to the URDF's effort limits. Null without the simulator.
std::unique_ptr<TorqueHold> make_gravity_hold(const sim::ArmConfig& config, bool robot_compensates_gravity);

}  // namespace purkinje::app
