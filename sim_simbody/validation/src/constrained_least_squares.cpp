#include "purkinje/sim/constrained_least_squares.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "purkinje/sim/pseudo_inertia.hpp"

namespace purkinje::sim {
namespace {

using Eigen::Index;
using Eigen::Matrix4d;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// dJ~/dx_a for the ten scaled coordinates (pseudo_inertia.hpp's order).
const std::array<Matrix4d, 10>& coordinate_basis() {
  static const std::array<Matrix4d, 10> basis = [] {
    std::array<Matrix4d, 10> b;
    for (Index a = 0; a < 10; ++a) b[static_cast<std::size_t>(a)] = pseudo_inertia_matrix(ScaledPseudoInertia::Unit(a));
    return b;
  }();
  return basis;
}

// The barrier -sum log det(J~_i - eps 1) - sum log x_k, its gradient and Hessian; +inf outside.
struct Barrier {
  const ParameterConstraints& c;

  double value(const VectorXd& x) const {
    double v = 0.0;
    for (const std::size_t k : c.rigid_bodies) {
      const Matrix4d J = shifted(x, k);
      const Eigen::LLT<Matrix4d> llt(J);
      if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
      const Matrix4d& L = llt.matrixL();
      for (Index i = 0; i < 4; ++i) {
        if (!(L(i, i) > 0.0)) return std::numeric_limits<double>::infinity();
        v -= 2.0 * std::log(L(i, i));
      }
    }
    for (const std::size_t k : c.nonnegative) {
      const double xk = x[static_cast<Index>(k)];
      if (!(xk > 0.0)) return std::numeric_limits<double>::infinity();
      v -= std::log(xk);
    }
    return v;
  }

  void add_derivatives(const VectorXd& x, VectorXd& gradient, MatrixXd& hessian) const {
    const auto& E = coordinate_basis();
    for (const std::size_t k : c.rigid_bodies) {
      const Matrix4d M = shifted(x, k).inverse();
      std::array<Matrix4d, 10> ME;
      for (std::size_t a = 0; a < 10; ++a) ME[a] = M * E[a];
      const auto at = static_cast<Index>(k);
      for (std::size_t a = 0; a < 10; ++a) {
        gradient[at + static_cast<Index>(a)] -= ME[a].trace();
        for (std::size_t b = 0; b <= a; ++b) {
          const double h = (ME[a] * ME[b]).trace();
          hessian(at + static_cast<Index>(a), at + static_cast<Index>(b)) += h;
          if (b != a) hessian(at + static_cast<Index>(b), at + static_cast<Index>(a)) += h;
        }
      }
    }
    for (const std::size_t k : c.nonnegative) {
      const auto i = static_cast<Index>(k);
      gradient[i] -= 1.0 / x[i];
      hessian(i, i) += 1.0 / (x[i] * x[i]);
    }
  }

  double degree() const { return 4.0 * static_cast<double>(c.rigid_bodies.size()) + static_cast<double>(c.nonnegative.size()); }

  Matrix4d shifted(const VectorXd& x, std::size_t k) const {
    return pseudo_inertia_matrix(x.segment<10>(static_cast<Index>(k))) - c.min_eigenvalue * Matrix4d::Identity();
  }
};

// A strictly feasible point near x: each body's eigenvalues lifted to twice the bound plus a
// margin of its own size, each bound coordinate to a small positive value.
VectorXd interior_start(const ParameterConstraints& c, const VectorXd& x) {
  VectorXd z = x;
  for (const std::size_t k : c.rigid_bodies) {
    const auto at = static_cast<Index>(k);
    const Eigen::SelfAdjointEigenSolver<Matrix4d> eig(pseudo_inertia_matrix(z.segment<10>(at)));
    const double floor = 2.0 * c.min_eigenvalue + 1e-3 * std::max(eig.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
    const Eigen::Vector4d lifted = eig.eigenvalues().cwiseMax(floor);
    z.segment<10>(at) = scaled_coordinates(eig.eigenvectors() * lifted.asDiagonal() * eig.eigenvectors().transpose());
  }
  for (const std::size_t k : c.nonnegative) {
    const auto i = static_cast<Index>(k);
    z[i] = std::max(z[i], 1e-3 * (1.0 + std::abs(z[i])));
  }
  return z;
}

}  // namespace

Eigen::VectorXd project(const ParameterConstraints& c, const Eigen::VectorXd& x) {
  Eigen::VectorXd z = x;
  for (const std::size_t k : c.rigid_bodies) {
    const auto block = static_cast<Index>(k);
    z.segment<10>(block) = project_to_rigid_body(z.segment<10>(block), c.min_eigenvalue);
  }
  for (const std::size_t k : c.nonnegative) z[static_cast<Index>(k)] = std::max(z[static_cast<Index>(k)], 0.0);
  return z;
}

bool satisfies(const ParameterConstraints& c, const Eigen::VectorXd& x) {
  for (const std::size_t k : c.rigid_bodies)
    if (smallest_eigenvalue(x.segment<10>(static_cast<Index>(k))) < c.min_eigenvalue) return false;
  for (const std::size_t k : c.nonnegative)
    if (x[static_cast<Index>(k)] < 0.0) return false;
  return true;
}

ConstrainedSolution solve_constrained_least_squares(const Eigen::MatrixXd& P, const Eigen::VectorXd& q,
                                                    const ParameterConstraints& constraints, double tolerance) {
  ConstrainedSolution out;
  const VectorXd free_minimum = Eigen::LLT<MatrixXd>(P).solve(q);
  if (satisfies(constraints, free_minimum)) {
    out.x = free_minimum;
    out.converged = true;
    return out;
  }
  const Barrier barrier{constraints};
  const auto f = [&](const VectorXd& x) { return 0.5 * x.dot(P * x) - q.dot(x); };
  VectorXd x = interior_start(constraints, free_minimum);
  const Index n = x.size();
  // Start where the objective's pull and the barrier's push are of one size.
  VectorXd g_barrier = VectorXd::Zero(n);
  MatrixXd h_barrier = MatrixXd::Zero(n, n);
  barrier.add_derivatives(x, g_barrier, h_barrier);
  double t = std::max(g_barrier.norm() / std::max((P * x - q).norm(), 1e-300), 1e-12);
  constexpr int kMaxNewtonSteps = 2000;
  constexpr double kGrowth = 20.0;
  while (out.iterations < kMaxNewtonSteps) {
    for (int step = 0; step < 100 && out.iterations < kMaxNewtonSteps; ++step, ++out.iterations) {
      VectorXd gradient = t * (P * x - q);
      MatrixXd hessian = t * P;
      barrier.add_derivatives(x, gradient, hessian);
      const VectorXd dx = hessian.ldlt().solve(-gradient);
      const double decrement_sq = -gradient.dot(dx);
      if (!(decrement_sq > 2e-12)) break;
      const double value = t * f(x) + barrier.value(x);
      double s = 1.0;
      while (s > 1e-12 && !(t * f(x + s * dx) + barrier.value(x + s * dx) <= value - 0.25 * s * decrement_sq)) s *= 0.5;
      if (s <= 1e-12) break;
      x += s * dx;
    }
    if (barrier.degree() / t < tolerance * (1.0 + std::abs(f(x)))) {
      out.converged = true;
      break;
    }
    t *= kGrowth;
  }
  out.x = x;
  return out;
}

}  // namespace purkinje::sim
