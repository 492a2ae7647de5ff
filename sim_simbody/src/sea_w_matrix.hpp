// The arm's stiff linear part, for a Rosenbrock-W step: W = I - c J, where J holds only
// what makes the equations stiff and is constant in the state but for the mass matrix M:
// per joint the SEA spring k and damper b between rotor and link, the link damping d and
// the S1 assist slope s, acting through M^-1 on the links and through 1/J_r on the rotor.
// Gravity, Coriolis and the end-effector perturbations stay out of J (a W-method keeps its
// order for any J; J only has to hold the stiff modes for stability). No Simbody here.
#pragma once

#include <array>
#include <cstddef>

#include "purkinje/types/joint_types.hpp"

namespace purkinje::sim::detail {

// Mobilities the solver holds: the arm's joints plus a payload's ball (3).
inline constexpr std::size_t kMaxMobilities = kMaxJoints + 3;

// One joint's stiff terms and where its coordinates sit in the state y = (q, u, z).
struct StiffJoint {
  int q = 0;         // link angle in y (a pin: qdot = u)
  int mobility = 0;  // its row of M; its rate is y[u_start + mobility]
  int rotor = -1;    // rotor angle in y, its rate at rotor + 1; -1: rigid joint
  double stiffness_nm_per_rad = 0.0;
  double damping_nms_per_rad = 0.0;       // SEA damper, rotor to link
  double link_damping_nms_per_rad = 0.0;  // URDF damping, link to ground
  double assist_slope_nm_per_rad = 0.0;   // S1 assist spring: -slope * q on the link
  double rotor_inertia_kgm2 = 1.0;
};

class SeaWMatrix {
 public:
  // The joints; n_mobilities rows of M, whose rates start at y index u_start.
  void set_joints(const std::array<StiffJoint, kMaxJoints>& joints, std::size_t n_joints, std::size_t n_mobilities,
                  int u_start);
  // W = I - c J with the mass matrix M (row-major, n_mobilities^2, symmetric positive definite).
  // Returns false when the reduced matrix is not positive definite (M not a mass matrix).
  bool factor(const double* mass_matrix, double c);
  // k = W^-1 r over the whole y (ny entries). y entries the joints do not name solve as
  // identity rows (W's rows there are I: other q, e.g. a ball's quaternion), but the
  // mobilities, which couple through M.
  void solve(const double* r, double* k, std::size_t ny) const;

  double c() const { return c_; }

 private:
  std::array<StiffJoint, kMaxJoints> joints_{};
  std::size_t n_joints_ = 0;
  std::size_t n_ = 0;  // mobilities
  int u_start_ = 0;
  double c_ = 0.0;
  std::array<double, kMaxMobilities * kMaxMobilities> mass_{};      // M
  std::array<double, kMaxMobilities * kMaxMobilities> cholesky_{};  // L of M + diag(sigma), lower
  std::array<double, kMaxJoints> rotor_beta_{};  // k_rate = alpha + beta k_u on each rotor
  std::array<double, kMaxJoints> rotor_d_{};     // 1 + c b / J_r + c^2 k / J_r
};

}  // namespace purkinje::sim::detail
