// Inverse kinematics by damped least squares on a URDF chain: the hand to a point (and, asked,
// an orientation), inside the joint limits less a margin, from the previous sample's solution
// (so a path stays on one branch), a redundant arm's spare freedom pulled towards a rest pose
// through the Jacobian's null space.
#pragma once

#include <vector>

#include "arm/chain_kinematics.hpp"

namespace purkinje::app {

struct IkOptions {
  bool hold_orientation = true;      // 6 task rows; false: the hand point only (3 rows)
  double damping = 1e-4;             // lambda of (J J^T + lambda^2 1): bounded steps near a singularity
  double position_tolerance_m = 1e-6;
  double orientation_tolerance_rad = 1e-6;
  int max_iterations = 200;
  double rest_pull = 0.05;           // the fraction of the way to the rest pose taken per solve, in the null space
  double limit_margin_rad = 0.0;     // kept from each <limit lower/upper>
};

struct IkTarget {
  Vec3 position_m{};
  Mat3 rotation{};  // used when hold_orientation
};

struct IkResult {
  std::vector<double> q_rad;
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int iterations = 0;
};

class InverseKinematics {
 public:
  // `rest_rad`: the pose the spare freedom is pulled towards (one per joint).
  InverseKinematics(const ChainKinematics& kinematics, std::vector<double> rest_rad, IkOptions options);

  // From `seed` (the previous sample's solution): one null-space step towards the rest pose,
  // then damped least-squares steps until within tolerance or max_iterations. Never throws;
  // the caller checks the errors.
  IkResult solve(const IkTarget& target, const std::vector<double>& seed) const;

 private:
  const ChainKinematics& kinematics_;
  std::vector<double> rest_rad_;
  IkOptions options_;
  std::vector<double> lower_rad_, upper_rad_;
};

}  // namespace purkinje::app
