// The reduced solve of W = I - c J against W itself, assembled entry by entry from the
// arm's linear equations (sea_w_matrix.hpp); exact up to round-off.
#include "sea_w_matrix.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace purkinje::sim::detail {
namespace {

// y = (q: 7 link angles + 4 of a ball's quaternion, u: 7 + 3 mobilities, z: rotor pairs).
constexpr std::size_t kJoints = 7, kNq = 11, kNu = 10;

struct Problem {
  std::array<StiffJoint, kMaxJoints> joints{};
  std::size_t ny = 0;
  std::vector<double> mass;  // kNu x kNu, row-major
};

// Baxter-like figures with a rigid joint (index 2) and the assist spring on joint 1; M random
// symmetric positive definite, strongly coupled.
Problem make_problem() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Problem p;
  int z = static_cast<int>(kNq + kNu);
  for (std::size_t j = 0; j < kJoints; ++j) {
    StiffJoint& jt = p.joints[j];
    jt.q = static_cast<int>(j);
    jt.mobility = static_cast<int>(j);
    jt.link_damping_nms_per_rad = 0.7;
    if (j == 1) jt.assist_slope_nm_per_rad = 24.3;
    if (j == 2) continue;  // rigid
    jt.rotor = z;
    z += 2;
    jt.stiffness_nm_per_rad = j < 4 ? 843.0 : 250.0;
    jt.damping_nms_per_rad = j < 4 ? 5.0 : 1.0;
    jt.rotor_inertia_kgm2 = j < 4 ? 0.05 : 0.01;
  }
  p.ny = static_cast<std::size_t>(z);
  std::vector<double> a(kNu * kNu);
  for (double& v : a) v = uni(rng);
  p.mass.assign(kNu * kNu, 0.0);
  for (std::size_t i = 0; i < kNu; ++i) {
    for (std::size_t k = 0; k < kNu; ++k) {
      double sum = i == k ? 1e-3 : 0.0;  // the hand's own inertia is about 6e-4 kg m^2
      for (std::size_t p2 = 0; p2 < kNu; ++p2) sum += 0.1 * a[i * kNu + p2] * a[k * kNu + p2];
      p.mass[i * kNu + k] = sum;
    }
  }
  return p;
}

// J by rows, straight from the equations (q' = u on links; M u' = tau; rotor J_r w' = -sea).
std::vector<double> jacobian(const Problem& p) {
  const std::size_t ny = p.ny;
  std::vector<double> jac(ny * ny, 0.0);
  // M^-1 by Gauss-Jordan: a check needs no cleverness.
  std::vector<double> m = p.mass, inv(kNu * kNu, 0.0);
  for (std::size_t i = 0; i < kNu; ++i) inv[i * kNu + i] = 1.0;
  for (std::size_t c = 0; c < kNu; ++c) {
    const double pivot = m[c * kNu + c];
    for (std::size_t k = 0; k < kNu; ++k) {
      m[c * kNu + k] /= pivot;
      inv[c * kNu + k] /= pivot;
    }
    for (std::size_t r = 0; r < kNu; ++r) {
      if (r == c) continue;
      const double f = m[r * kNu + c];
      for (std::size_t k = 0; k < kNu; ++k) {
        m[r * kNu + k] -= f * m[c * kNu + k];
        inv[r * kNu + k] -= f * inv[c * kNu + k];
      }
    }
  }
  std::vector<double> dtau(kNu * ny, 0.0);  // d tau_mobility / d y
  for (std::size_t j = 0; j < kJoints; ++j) {
    const StiffJoint& jt = p.joints[j];
    const std::size_t row = static_cast<std::size_t>(jt.mobility);
    const std::size_t u = kNq + row;
    jac[static_cast<std::size_t>(jt.q) * ny + u] = 1.0;
    dtau[row * ny + static_cast<std::size_t>(jt.q)] = -(jt.stiffness_nm_per_rad + jt.assist_slope_nm_per_rad);
    dtau[row * ny + u] = -(jt.damping_nms_per_rad + jt.link_damping_nms_per_rad);
    if (jt.rotor < 0) continue;
    const std::size_t th = static_cast<std::size_t>(jt.rotor), w = th + 1;
    dtau[row * ny + th] = jt.stiffness_nm_per_rad;
    dtau[row * ny + w] = jt.damping_nms_per_rad;
    jac[th * ny + w] = 1.0;
    const double k = jt.stiffness_nm_per_rad / jt.rotor_inertia_kgm2, b = jt.damping_nms_per_rad / jt.rotor_inertia_kgm2;
    jac[w * ny + static_cast<std::size_t>(jt.q)] = k;
    jac[w * ny + u] = b;
    jac[w * ny + th] = -k;
    jac[w * ny + w] = -b;
  }
  for (std::size_t i = 0; i < kNu; ++i) {
    for (std::size_t c = 0; c < ny; ++c) {
      double sum = 0.0;
      for (std::size_t k = 0; k < kNu; ++k) sum += inv[i * kNu + k] * dtau[k * ny + c];
      jac[(kNq + i) * ny + c] = sum;
    }
  }
  return jac;
}

TEST(SeaWMatrix, SolveInvertsIMinusCJ) {
  const Problem p = make_problem();
  const std::vector<double> jac = jacobian(p);
  SeaWMatrix w;
  w.set_joints(p.joints, kJoints, kNu, static_cast<int>(kNq));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  // gamma h at 2 ms and 1 ms, and a step a thousand times shorter.
  for (double c : {0.2928932188 * 2e-3, 0.2928932188 * 1e-3, 0.2928932188 * 2e-6}) {
    ASSERT_TRUE(w.factor(p.mass.data(), c));
    std::vector<double> r(p.ny), k(p.ny);
    for (double& v : r) v = uni(rng);
    w.solve(r.data(), k.data(), p.ny);
    double worst = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < p.ny; ++i) {
      double wk = k[i];
      for (std::size_t col = 0; col < p.ny; ++col) wk -= c * jac[i * p.ny + col] * k[col];
      worst = std::max(worst, std::abs(wk - r[i]));
      scale = std::max(scale, std::abs(k[i]));
    }
    // Round-off: entries of c J reach c k / J_r ~ 15 at 2 ms; 1e-12 leaves a factor of 100.
    EXPECT_LT(worst, 1e-12 * std::max(1.0, scale)) << "c = " << c;
  }
}

// The ball's quaternion rows are I in W: they pass through unchanged.
TEST(SeaWMatrix, RowsNoJointNamesPassThrough) {
  const Problem p = make_problem();
  SeaWMatrix w;
  w.set_joints(p.joints, kJoints, kNu, static_cast<int>(kNq));
  ASSERT_TRUE(w.factor(p.mass.data(), 1e-3));
  std::vector<double> r(p.ny, 0.0), k(p.ny, 0.0);
  for (std::size_t i = kJoints; i < kNq; ++i) r[i] = 0.25 * static_cast<double>(i);
  w.solve(r.data(), k.data(), p.ny);
  for (std::size_t i = kJoints; i < kNq; ++i) EXPECT_EQ(k[i], r[i]);
  for (std::size_t i = kNq; i < p.ny; ++i) EXPECT_EQ(k[i], 0.0);
}

TEST(SeaWMatrix, RefusesAMatrixThatIsNotPositiveDefinite) {
  Problem p = make_problem();
  p.mass[0] = -1.0;
  SeaWMatrix w;
  w.set_joints(p.joints, kJoints, kNu, static_cast<int>(kNq));
  EXPECT_FALSE(w.factor(p.mass.data(), 1e-3));
}

}  // namespace
}  // namespace purkinje::sim::detail
