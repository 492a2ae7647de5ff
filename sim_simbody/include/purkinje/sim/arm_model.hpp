// Rigid-body services on the URDF arm (no actuators): inverse dynamics, gravity,
// potential energy, forward kinematics. Simbody inside, hidden behind a pimpl.
//
// Frames and signs: the base link's frame is the world; gravity is 9.81 m/s^2 along its
// -z (true of Baxter's arm mounts, rotated about z only). Torques are the ones a joint
// actuator must supply: tau = M(q) qddot + C(q, qdot) + G(q) + damping * qdot - assist(q)
// + friction(qdot) (identified friction, when given; see joint_friction.hpp).
//
// Not thread-safe: each call reuses one internal Simbody state. Calls do not allocate
// after construction, so an owner may use one instance on its RT thread.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "purkinje/sim/arm_config.hpp"
#include "purkinje/sim/joint_friction.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::sim {

inline constexpr double kGravity_m_s2 = 9.81;

class ArmModel {
 public:
  // Throws SimulationError if the chain has more than kMaxJoints joints, the assist
  // spring is enabled and names a joint the chain lacks, or friction is neither empty (none)
  // nor one entry per joint.
  explicit ArmModel(const Chain& chain, const AssistSpring& assist = {}, std::vector<JointFriction> friction = {});
  ~ArmModel();
  ArmModel(ArmModel&&) noexcept;
  ArmModel& operator=(ArmModel&&) noexcept;
  ArmModel(const ArmModel&) = delete;
  ArmModel& operator=(const ArmModel&) = delete;

  std::size_t dof() const noexcept;
  const Chain& chain() const noexcept;
  const AssistSpring& assist_spring() const noexcept;
  JointFriction joint_friction(std::size_t joint) const noexcept;  // zero without friction


  // Joint torques incl. gravity, URDF damping, friction, and minus the S1 assist spring if enabled.
  JointVector inverse_dynamics_nm(const JointVector& q_rad, const JointVector& qdot_rad_s,
                                  const JointVector& qddot_rad_s2) const;
  // G(q) = dV/dq: what the joints must supply to hold the arm still (no assist spring).
  JointVector gravity_torque_nm(const JointVector& q_rad) const;
  // Torque the S1 assist spring applies to the link (zero everywhere if disabled).
  JointVector assist_torque_nm(const JointVector& q_rad) const;
  // Holding torque at rest: gravity_torque_nm - assist_torque_nm + the friction's offsets.
  JointVector holding_torque_nm(const JointVector& q_rad) const;
  // Gravitational potential energy, zero with every link COM at base height.
  double potential_energy_j(const JointVector& q_rad) const;
  // The chain's tool point, base frame.
  std::array<double, 3> end_effector_position_m(const JointVector& q_rad) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace purkinje::sim
