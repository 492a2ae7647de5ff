#include "purkinje/sim/pseudo_inertia.hpp"

#include <cmath>

namespace purkinje::sim {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;

}  // namespace

LinkScale link_scale(const Inertial& prior) {
  const LinkParameters pi = link_parameters(prior);
  // tr(Sigma) = (Ixx + Iyy + Izz) / 2 about the origin = the mass's mean squared distance times m.
  const double trace_sigma = 0.5 * (pi[4] + pi[5] + pi[6]);
  LinkScale s;
  s.mass_kg = prior.mass_kg;
  s.length_m = std::sqrt(std::max(trace_sigma / prior.mass_kg, 1e-12));
  return s;
}

Eigen::Matrix<double, 10, 10> standard_from_scaled(const LinkScale& s) {
  const double m0 = s.mass_kg, r = s.length_m;
  const double first = m0 * r / kSqrt2, second = m0 * r * r;
  Eigen::Matrix<double, 10, 10> T = Eigen::Matrix<double, 10, 10>::Zero();
  T(0, 9) = m0;  // m
  T(1, 6) = first;  // m c_x = J14
  T(2, 7) = first;
  T(3, 8) = first;
  // I = tr(Sigma) 1 - Sigma: Ixx = Syy + Szz, Ixy = -Sxy, ...
  T(4, 1) = second;
  T(4, 2) = second;
  T(5, 0) = second;
  T(5, 2) = second;
  T(6, 0) = second;
  T(6, 1) = second;
  T(7, 3) = -second / kSqrt2;
  T(8, 4) = -second / kSqrt2;
  T(9, 5) = -second / kSqrt2;
  return T;
}

LinkParameters standard_parameter_scales(const LinkScale& s) {
  const double m0 = s.mass_kg, r = s.length_m;
  return {m0, m0 * r, m0 * r, m0 * r, m0 * r * r, m0 * r * r, m0 * r * r, m0 * r * r, m0 * r * r, m0 * r * r};
}

Eigen::Matrix4d pseudo_inertia_matrix(const ScaledPseudoInertia& x) {
  Eigen::Matrix4d J;
  J << x[0], x[3] / kSqrt2, x[4] / kSqrt2, x[6] / kSqrt2,  //
      x[3] / kSqrt2, x[1], x[5] / kSqrt2, x[7] / kSqrt2,   //
      x[4] / kSqrt2, x[5] / kSqrt2, x[2], x[8] / kSqrt2,   //
      x[6] / kSqrt2, x[7] / kSqrt2, x[8] / kSqrt2, x[9];
  return J;
}

ScaledPseudoInertia scaled_coordinates(const Eigen::Matrix4d& J) {
  ScaledPseudoInertia x;
  x << J(0, 0), J(1, 1), J(2, 2), kSqrt2 * J(0, 1), kSqrt2 * J(0, 2), kSqrt2 * J(1, 2), kSqrt2 * J(0, 3),
      kSqrt2 * J(1, 3), kSqrt2 * J(2, 3), J(3, 3);
  return x;
}

ScaledPseudoInertia project_to_rigid_body(const ScaledPseudoInertia& x, double min_eigenvalue) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(pseudo_inertia_matrix(x));
  if (eig.eigenvalues().minCoeff() >= min_eigenvalue) return x;
  const Eigen::Vector4d clamped = eig.eigenvalues().cwiseMax(min_eigenvalue);
  return scaled_coordinates(eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose());
}

double smallest_eigenvalue(const ScaledPseudoInertia& x) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(pseudo_inertia_matrix(x), Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

}  // namespace purkinje::sim
