// The stiffness estimator against analytic cases: a rigid link under a PD (stiffness P), the same
// link behind a series spring (1/k = 1/P + 1/k_spring with the PD on the motor; P with the PD on
// the link, as the simulated arm's POSITION mode), a 2-link arm (K_cart = J^-T K_joint J^-1 at
// the pose), and a driven mass-spring-damper's dynamic stiffness |k - m w^2 + i c w|. The plants
// are integrated here (RK4 at 0.1 ms) and sampled at the loop's 2 ms, as the experiment's trials are.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "experiment/stiffness.hpp"

namespace purkinje::app {
namespace {

using State = std::vector<double>;
using Derivative = std::function<State(double, const State&)>;

constexpr double kSamplePeriodS = 0.002;  // the control loop's period
constexpr double kStepS = 1e-4;

// y(t) at every 2 ms sample over [0, seconds), RK4.
std::vector<State> integrate(const Derivative& f, State y, double seconds) {
  std::vector<State> out;
  const int per_sample = static_cast<int>(std::lround(kSamplePeriodS / kStepS));
  double t = 0.0;
  const auto axpy = [](const State& a, double h, const State& b) {
    State r = a;
    for (std::size_t i = 0; i < r.size(); ++i) r[i] += h * b[i];
    return r;
  };
  for (std::size_t k = 0; k < static_cast<std::size_t>(std::lround(seconds / kSamplePeriodS)); ++k) {
    out.push_back(y);
    for (int s = 0; s < per_sample; ++s, t += kStepS) {
      const State k1 = f(t, y), k2 = f(t + kStepS / 2, axpy(y, kStepS / 2, k1));
      const State k3 = f(t + kStepS / 2, axpy(y, kStepS / 2, k2)), k4 = f(t + kStepS, axpy(y, kStepS, k3));
      for (std::size_t i = 0; i < y.size(); ++i) y[i] += kStepS / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  return out;
}

std::vector<double> component(const std::vector<State>& ys, std::size_t i) {
  std::vector<double> v;
  for (const State& y : ys) v.push_back(y[i]);
  return v;
}

// The experiment's rule: the step from 0.2 s, the deflection its mean over [0.5 s, 1.0 s) after onset.
constexpr double kOnsetS = 0.2;
const std::size_t kFirst = static_cast<std::size_t>(std::lround((kOnsetS + 0.5) / kSamplePeriodS));
const std::size_t kLast = static_cast<std::size_t>(std::lround((kOnsetS + 1.0) / kSamplePeriodS));

// A point mass m at L on a horizontal link (no gravity), at q = 0 its tip at (L, 0): a tangential
// (y) tip force F_y gives the joint L F_y. rotor_spring_nm_per_rad 0: rigid, the PD on the link;
// else the PD drives a rotor J_r behind a spring k (damper b) on the motor angle or the link angle.
struct Link {
  double m = 1.0, length_m = 0.5, p = 50.0, d = 5.0;
  double spring_k = 0.0, spring_b = 5.0, rotor_j = 0.02;
  double link_damping = 2.0;  // behind the spring: what settles the link mode within 0.5 s (to 4e-4)
  bool pd_on_motor = true;
};

// The tip's y over a trial with force_y_n from kOnsetS (state: q, qd[, theta, thetad]).
std::vector<double> tip_y(const Link& l, double force_y_n) {
  const double ml2 = l.m * l.length_m * l.length_m;
  const Derivative f = [&](double t, const State& y) -> State {
    const double f_n = t >= kOnsetS ? force_y_n : 0.0;
    if (l.spring_k == 0.0) return {y[1], (-l.p * y[0] - l.d * y[1] + l.length_m * std::cos(y[0]) * f_n) / ml2};
    const double spring_nm = l.spring_k * (y[2] - y[0]) + l.spring_b * (y[3] - y[1]);
    const double measured = l.pd_on_motor ? y[2] : y[0], measured_rate = l.pd_on_motor ? y[3] : y[1];
    const double motor_nm = -l.p * measured - l.d * measured_rate;
    return {y[1], (spring_nm - l.link_damping * y[1] + l.length_m * std::cos(y[0]) * f_n) / ml2, y[3],
            (motor_nm - spring_nm) / l.rotor_j};
  };
  std::vector<double> y;
  for (const State& s : integrate(f, State(l.spring_k == 0.0 ? 2 : 4, 0.0), 1.5))
    y.push_back(l.length_m * std::sin(s[0]));
  return y;
}

// Cartesian (1 axis) and joint stiffness from a 1 N tangential step against the trial without it.
// 1 N: dq = L F / P = 0.01 rad, where sin and cos are linear to 2e-5.
std::array<double, 2> link_stiffness(const Link& l) {
  constexpr double kForceN = 1.0;
  const double deflection_m = mean_deflection(tip_y(l, kForceN), tip_y(l, 0.0), kFirst, kLast);
  const StiffnessEstimate cart = cartesian_stiffness({{kForceN}}, {{deflection_m}});
  EXPECT_TRUE(cart.valid);
  const double dq_rad = std::asin(deflection_m / l.length_m);
  return {cart.eigenvalues.at(0), joint_stiffness({{l.length_m * kForceN}}, {{dq_rad}}).at(0)};
}

TEST(Stiffness, RigidLinkUnderAPdHasStiffnessP) {
  const Link l;  // omega = sqrt(P / m L^2) = 14 rad/s, zeta 0.71: settled to 1e-3 by 0.5 s
  const auto [cart, joint] = link_stiffness(l);
  EXPECT_NEAR(joint, l.p, 1e-3 * l.p);
  EXPECT_NEAR(cart, l.p / (l.length_m * l.length_m), 1e-3 * cart);  // K_cart = K_joint / L^2
}

TEST(Stiffness, SeriesSpringAddsItsComplianceWhenThePdActsOnTheMotor) {
  Link l;
  l.spring_k = 200.0;  // 1/k = 1/50 + 1/200: 40 N m/rad
  const double series = 1.0 / (1.0 / l.p + 1.0 / l.spring_k);
  const auto [cart, joint] = link_stiffness(l);
  EXPECT_NEAR(joint, series, 2e-3 * series);
  EXPECT_NEAR(cart, series / (l.length_m * l.length_m), 2e-3 * cart);
}

TEST(Stiffness, SeriesSpringLeavesPWhenThePdMeasuresTheLink) {
  Link l;  // the simulated arm's POSITION mode: the PID reads the link angle, so the spring's
  l.spring_k = 200.0;  // stretch is corrected: steady P (q - q0) = L F whatever k is
  l.pd_on_motor = false;
  const auto [cart, joint] = link_stiffness(l);
  EXPECT_NEAR(joint, l.p, 2e-3 * l.p);
}

// A 2-link planar arm, joints diag(k1, k2) about q0: the static deflection under a tip force F
// solves K (q - q0) = J(q)^T F (Newton), with no linearisation; the estimate from x and y steps
// must be J^-T K J^-1 at q0 to O(F / K).
struct TwoLink {
  double l1 = 0.6, l2 = 0.4, k1 = 300.0, k2 = 80.0;
  std::array<double, 2> q0{0.3, 1.2};
  std::array<double, 2> tip(const std::array<double, 2>& q) const {
    return {l1 * std::cos(q[0]) + l2 * std::cos(q[0] + q[1]), l1 * std::sin(q[0]) + l2 * std::sin(q[0] + q[1])};
  }
  std::array<std::array<double, 2>, 2> jacobian(const std::array<double, 2>& q) const {
    const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
    return {{{-l1 * s1 - l2 * s12, -l2 * s12}, {l1 * c1 + l2 * c12, l2 * c12}}};
  }
  std::array<double, 2> equilibrium(const std::array<double, 2>& f) const {
    std::array<double, 2> q = q0;
    for (int it = 0; it < 50; ++it) {
      const auto j = jacobian(q);
      const double r0 = k1 * (q[0] - q0[0]) - (j[0][0] * f[0] + j[1][0] * f[1]);
      const double r1 = k2 * (q[1] - q0[1]) - (j[0][1] * f[0] + j[1][1] * f[1]);
      // The residual's Jacobian without J's own derivative: a contraction for |F| << K / L.
      q[0] -= r0 / k1, q[1] -= r1 / k2;
    }
    return q;
  }
};

TEST(Stiffness, TwoLinkArmGivesJacobianMappedJointStiffness) {
  const TwoLink arm;
  constexpr double kForceN = 0.05;  // dq ~ F L / k ~ 2e-4 rad: the map's curvature is O(dq) = 1e-4 of K
  Matrix forces, deflections, torques, joint_deflections;
  const auto j = arm.jacobian(arm.q0);
  const auto x0 = arm.tip(arm.q0);
  for (const std::array<double, 2> f : {std::array<double, 2>{kForceN, 0.0}, std::array<double, 2>{0.0, kForceN}}) {
    const auto q = arm.equilibrium(f);
    const auto x = arm.tip(q);
    forces.push_back({f[0], f[1]});
    deflections.push_back({x[0] - x0[0], x[1] - x0[1]});
    torques.push_back({j[0][0] * f[0] + j[1][0] * f[1], j[0][1] * f[0] + j[1][1] * f[1]});
    joint_deflections.push_back({q[0] - arm.q0[0], q[1] - arm.q0[1]});
  }
  // J^-T K J^-1 in closed form: J^-1 = adj(J) / det(J).
  const double det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
  const double inv[2][2] = {{j[1][1] / det, -j[0][1] / det}, {-j[1][0] / det, j[0][0] / det}};
  const double k[2] = {arm.k1, arm.k2};
  double want[2][2] = {};
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c)
      for (int m = 0; m < 2; ++m) want[r][c] += inv[m][r] * k[m] * inv[m][c];
  const StiffnessEstimate e = cartesian_stiffness(forces, deflections);
  ASSERT_TRUE(e.valid);
  const double scale = std::abs(want[0][0]) + std::abs(want[1][1]);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(e.matrix[r][c], want[r][c], 1e-3 * scale) << r << c;
  EXPECT_LT(e.asymmetry, 1e-3);  // a conservative field: K is symmetric
  // Eigenvalues of the 2x2 in closed form; the least-stiff direction is the smaller's.
  const double tr = want[0][0] + want[1][1], dt = want[0][0] * want[1][1] - want[0][1] * want[1][0];
  const double lo = 0.5 * (tr - std::sqrt(tr * tr - 4 * dt)), hi = 0.5 * (tr + std::sqrt(tr * tr - 4 * dt));
  EXPECT_NEAR(e.eigenvalues[0], lo, 1e-3 * scale);
  EXPECT_NEAR(e.eigenvalues[1], hi, 1e-3 * scale);
  const double residual = (want[0][0] - lo) * e.least_stiff_direction[0] + want[0][1] * e.least_stiff_direction[1];
  EXPECT_NEAR(residual, 0.0, 1e-3 * scale);
  const std::vector<double> kj = joint_stiffness(torques, joint_deflections);
  EXPECT_NEAR(kj[0], arm.k1, 1e-3 * arm.k1);
  EXPECT_NEAR(kj[1], arm.k2, 1e-3 * arm.k2);
}

TEST(Stiffness, SymmetricEigenOfARotatedDiagonal) {
  // R diag(1, 2, 3) R^T, R a rotation by 0.7 rad about z then 0.4 about x: eigenvalues 1, 2, 3,
  // the first eigenvector R's first column up to sign.
  const double a = 0.7, b = 0.4;
  const double rz[3][3] = {{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}};
  const double rx[3][3] = {{1, 0, 0}, {0, std::cos(b), -std::sin(b)}, {0, std::sin(b), std::cos(b)}};
  double r[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += rx[i][k] * rz[k][j];
  Matrix m(3, std::vector<double>(3, 0.0));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) m[i][j] += r[i][k] * (k + 1.0) * r[j][k];
  const SymmetricEigen e = symmetric_eigen(m);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(e.values[i], i + 1.0, 1e-12);
  const double dot = e.vectors[0][0] * r[0][0] + e.vectors[0][1] * r[1][0] + e.vectors[0][2] * r[2][0];
  EXPECT_NEAR(std::abs(dot), 1.0, 1e-12);
}

TEST(Stiffness, DeflectionsThatDoNotSpanTheAxesGiveNoMatrix) {
  EXPECT_FALSE(cartesian_stiffness({{1, 0}, {0, 1}}, {{1e-3, 0}, {2e-3, 0}}).valid);
  EXPECT_FALSE(cartesian_stiffness({{1, 0}}, {{1e-3, 0}}).valid);  // fewer probes than axes
}

// m x'' + c x' + k x = F0 sin(w t): after the transient |F| / |x| = |k - m w^2 + i c w|.
TEST(Stiffness, DynamicStiffnessOfADrivenMassSpringDamper) {
  const double m = 2.0, c = 20.0, k = 500.0, f0 = 3.0;  // 2.5 Hz, zeta 0.32: the transient decays as e^-5t
  for (double hz : {1.0, 5.0}) {
    const double w = 2.0 * M_PI * hz;
    const Derivative f = [&](double t, const State& y) -> State {
      return {y[1], (f0 * std::sin(w * t) - c * y[1] - k * y[0]) / m};
    };
    const std::vector<State> ys = integrate(f, {0.0, 0.0}, 5.0);
    std::vector<double> force;
    for (std::size_t i = 0; i < ys.size(); ++i) force.push_back(f0 * std::sin(w * i * kSamplePeriodS));
    // From 3 s (transient e^-15) over whole periods: 2 s = 2 and 10 periods.
    const double got = dynamic_stiffness(force, component(ys, 0), kSamplePeriodS, hz, 1500, 2500);
    const double want = std::hypot(k - m * w * w, c * w);
    EXPECT_NEAR(got, want, 2e-3 * want) << hz << " Hz";
  }
}

}  // namespace
}  // namespace purkinje::app
