// The physically consistent least-squares solve of identification: a convex quadratic
// minimised over parameters that must stay a rigid body (each link's scaled pseudo-inertia
// J~ >= eps 1, pseudo_inertia.hpp) and dissipative friction (viscous, Coulomb >= 0).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

namespace purkinje::sim {

struct ParameterConstraints {
  std::vector<std::size_t> rigid_bodies;  // first coordinate of each 10-block of scaled pseudo-inertia
  std::vector<std::size_t> nonnegative;   // coordinates that must be >= 0
  double min_eigenvalue = 1e-6;           // of each J~: strictly a body, in its prior's scale
};

// The nearest point (Euclidean) that satisfies every constraint: each block projected on its own.
Eigen::VectorXd project(const ParameterConstraints& constraints, const Eigen::VectorXd& x);
bool satisfies(const ParameterConstraints& constraints, const Eigen::VectorXd& x);

struct ConstrainedSolution {
  Eigen::VectorXd x;          // always satisfies the constraints
  int iterations = 0;         // Newton steps; 0 when the free minimum already satisfied them
  bool converged = false;
};

// min f(x) = 1/2 x^T P x - q^T x subject to the constraints, P symmetric positive definite.
// The free minimum if it satisfies them; otherwise the log-barrier interior-point method
// (Boyd and Vandenberghe, Convex Optimization, 11.3): Newton steps on t f(x) - sum log det(J~_i
// - eps 1) - sum log x_k from a strictly feasible start, t raised 20-fold per centring, until
// the duality gap m / t (m = 4 per body + 1 per bound) is below tolerance * (1 + |f(x)|).
// Newton's affine invariance makes P's conditioning irrelevant to its progress.
ConstrainedSolution solve_constrained_least_squares(const Eigen::MatrixXd& P, const Eigen::VectorXd& q,
                                                    const ParameterConstraints& constraints,
                                                    double tolerance = 1e-10);

}  // namespace purkinje::sim
