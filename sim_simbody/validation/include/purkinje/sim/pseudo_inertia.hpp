// A link's ten inertial parameters as its pseudo-inertia J = [[Sigma, h], [h^T, m]] (Sigma the
// mass's second moment about the link origin, h = m c): J is positive definite exactly when
// the parameters are a rigid body's (positive mass, inertia about the COM satisfying the
// triangle inequalities; Wensing, Kim and Slotine, IEEE RA-L 2018). Identification works in
// J scaled by a prior link's mass m0 and size r0, J~ = S J S / m0 with S = diag(1/r0, 1/r0,
// 1/r0, 1), so a URDF link's J~ is of order 1 whatever its size, and in coordinates whose
// Euclidean norm is J~'s Frobenius norm:
//   x = (J~11, J~22, J~33, r2 J~12, r2 J~13, r2 J~23, r2 J~14, r2 J~24, r2 J~34, J~44),  r2 = sqrt 2.
#pragma once

#include <Eigen/Dense>

#include "purkinje/sim/dynamics_regressor.hpp"
#include "purkinje/sim/urdf_chain.hpp"

namespace purkinje::sim {

using ScaledPseudoInertia = Eigen::Matrix<double, 10, 1>;

struct LinkScale {
  double mass_kg = 1.0;
  double length_m = 1.0;  // the RMS distance of the mass from the link origin
};
LinkScale link_scale(const Inertial& prior);

// pi = T x: the standard parameters (dynamics_regressor.hpp's order) of scaled coordinates.
Eigen::Matrix<double, 10, 10> standard_from_scaled(const LinkScale& scale);
// The standard parameters' own scales (m0, m0 r0 for first moments, m0 r0^2 for inertia).
LinkParameters standard_parameter_scales(const LinkScale& scale);

Eigen::Matrix4d pseudo_inertia_matrix(const ScaledPseudoInertia& x);
ScaledPseudoInertia scaled_coordinates(const Eigen::Matrix4d& j_scaled);

// The nearest x (Euclidean, i.e. Frobenius in J~) whose J~ has every eigenvalue >= min_eigenvalue.
ScaledPseudoInertia project_to_rigid_body(const ScaledPseudoInertia& x, double min_eigenvalue);
double smallest_eigenvalue(const ScaledPseudoInertia& x);

}  // namespace purkinje::sim
