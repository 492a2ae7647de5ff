// How SimbodyArm advances its Simbody system over one hold of the inputs: the Rosenbrock-W
// step of ros2_integrator.cpp (the default) or one of Simbody's own integrators (RK-Merson,
// SemiExplicitEuler2). The inputs (motor torque, perturbations) live outside the State, so
// each step_to() treats them as changed since the last.
#pragma once

#include <cstdint>
#include <memory>

#include <Simbody.h>

#include "purkinje/sim/arm_config.hpp"
#include "sea_w_matrix.hpp"

namespace purkinje::sim::detail {

class ArmIntegrator {
 public:
  virtual ~ArmIntegrator() = default;
  // Off-RT: start from s (realized to Velocity), forgetting every earlier step.
  virtual void initialize(const SimTK::State& s) = 0;
  // Integrates exactly to boundary_s under the inputs held now; the state ends realized
  // to Velocity. On the lockstep write's path.
  virtual void step_to(double boundary_s) = 0;
  virtual const SimTK::State& state() const = 0;
  // Evaluations of the equations of motion (realizations to Acceleration) since initialize().
  virtual std::uint64_t realizations() const = 0;
};

// What the Rosenbrock-W step needs beyond the system: the stiff joints (sea_w_matrix.hpp)
// and where a ball's quaternion sits in q (-1: none), renormalized after each step.
struct StiffLayout {
  std::array<StiffJoint, kMaxJoints> joints{};
  std::size_t n_joints = 0;
  int quaternion_q = -1;
};

// config.integrator names the scheme (arm_config.hpp); SimbodyArm has validated it.
std::unique_ptr<ArmIntegrator> make_arm_integrator(const SimTK::MultibodySystem& system, const ArmConfig& config,
                                                   const StiffLayout& layout);

// The Rosenbrock-W one (ros2_integrator.cpp).
std::unique_ptr<ArmIntegrator> make_ros2_integrator(const SimTK::MultibodySystem& system, const ArmConfig& config,
                                                    const StiffLayout& layout);

}  // namespace purkinje::sim::detail
