// The hand's pose and the geometric Jacobian of a URDF chain (sim::Chain), in its base frame:
// what inverse kinematics needs and the rigid-body model (sim::ArmModel, positions only) lacks.
// Plain arithmetic, no Simbody: a joint's frame is its parent's times the joint's <origin>,
// then the rotation about its <axis> by q.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "purkinje/sim/urdf_chain.hpp"

namespace purkinje::app {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;  // rows

struct HandPose {
  Vec3 position_m{};
  Mat3 rotation{};  // the last moving link's axes in the base frame
};

// 6 rows (linear velocity x y z, angular velocity x y z) by one column per joint.
using Jacobian = std::array<std::vector<double>, 6>;

class ChainKinematics {
 public:
  explicit ChainKinematics(sim::Chain chain);

  std::size_t dof() const noexcept { return chain_.joints.size(); }
  const sim::Chain& chain() const noexcept { return chain_; }

  HandPose pose(const std::vector<double>& q_rad) const;
  // The pose, and the Jacobian of the hand point and the hand's rotation at q.
  HandPose pose_and_jacobian(const std::vector<double>& q_rad, Jacobian& jacobian) const;

 private:
  sim::Chain chain_;
  std::vector<Mat3> origin_rotation_;  // each joint's <origin rpy>, fixed
};

// R_a R_b^T's rotation vector (axis times angle, rad): how far `to` is turned from `from`, base frame.
Vec3 rotation_error(const Mat3& to, const Mat3& from);

}  // namespace purkinje::app
