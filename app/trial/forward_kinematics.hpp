// The arm's end-effector position from its joint positions, after the URDF's chain: the run's
// end-effector path plot and the experiment's path figures and perturbation placement.
#pragma once

#include <array>
#include <functional>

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

}  // namespace purkinje::app
