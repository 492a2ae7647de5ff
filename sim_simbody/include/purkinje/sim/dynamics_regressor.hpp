// The arm's rigid-body inverse dynamics as a linear map of its inertial parameters,
// tau = Y(q, qdot, qddot) pi: the regressor of least-squares identification. The same
// Simbody chain ArmModel simulates supplies the kinematics; the Newton-Euler sums are linear
// in pi by construction, and tests hold Y pi_URDF to ArmModel's inverse dynamics.
//
// Per link (joint order) ten standard parameters in the link frame, inertia about the link
// origin: m, m c_x, m c_y, m c_z, Ixx, Iyy, Izz, Ixy, Ixz, Iyz. Gravity is included; URDF
// damping, friction and the assist spring are not.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::sim {

inline constexpr std::size_t kParametersPerLink = 10;
using LinkParameters = std::array<double, kParametersPerLink>;

// Inertial (mass, COM, inertia about the COM) <-> the ten standard parameters.
LinkParameters link_parameters(const Inertial& inertial);
// The inverse; meaningful only for mass > 0 (the COM is the first moment over the mass).
Inertial inertial_from_parameters(const LinkParameters& pi);

class DynamicsRegressor {
 public:
  // Throws SimulationError for an empty chain or one longer than kMaxJoints.
  explicit DynamicsRegressor(const Chain& chain);
  ~DynamicsRegressor();
  DynamicsRegressor(DynamicsRegressor&&) noexcept;
  DynamicsRegressor& operator=(DynamicsRegressor&&) noexcept;

  std::size_t dof() const noexcept;
  std::size_t columns() const noexcept { return kParametersPerLink * dof(); }

  // Y, row-major, dof() rows of columns(): row j is joint j's torque per unit parameter.
  // `rows` must hold dof() * columns() values. Does not allocate.
  void evaluate(const JointVector& q_rad, const JointVector& qdot_rad_s, const JointVector& qddot_rad_s2,
                double* rows) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace purkinje::sim
