// The position PID's gain rule (app/experiment/gain_rule) against its analytic reason: the roots
// against a polynomial of known roots; a rigid joint, where the best PD is critical damping
// (D = 2 sqrt(P M) - c, both poles at -sqrt(P / M)) and Routh-Hurwitz says when I = 2 P is stable
// (P > M); and every scaled gain set of the compliance experiment on the shipped arm, each joint's
// PID checked stable by Routh-Hurwitz on the SEA joint's characteristic polynomial written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "experiment/compliance_plan.hpp"
#include "experiment/gain_rule.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::app {
namespace {

using Poly = std::vector<double>;  // highest power first

Poly times(const Poly& a, const Poly& b) {
  Poly r(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

Poly plus(Poly a, const Poly& b, double sign = 1.0) {
  a.insert(a.begin(), b.size() > a.size() ? b.size() - a.size() : 0, 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) a[a.size() - b.size() + i] += sign * b[i];
  return a;
}

// Routh-Hurwitz: every root in the open left half-plane iff the first column of the Routh array
// is of one sign, nothing zero.
bool hurwitz_stable(const Poly& c) {
  const std::size_t n = c.size();
  std::vector<Poly> rows(n, Poly((n + 1) / 2 + 1, 0.0));
  for (std::size_t i = 0; i < n; ++i) rows[i % 2][i / 2] = c[i] / c[0];
  for (std::size_t r = 2; r < n; ++r) {
    if (rows[r - 1][0] == 0.0) return false;
    for (std::size_t k = 0; k + 1 < rows[r].size(); ++k)
      rows[r][k] = (rows[r - 1][0] * rows[r - 2][k + 1] - rows[r - 2][0] * rows[r - 1][k + 1]) / rows[r - 1][0];
  }
  return std::all_of(rows.begin(), rows.end(), [](const Poly& row) { return row[0] > 0.0; });
}

// The SEA joint under the PID on the link angle q: rotor J th'' = tau - k (th - q) - b (th' - q'),
// link M q'' = k (th - q) + b (th' - q') - c q', tau = -(P + I / s + D s) q. Eliminating th and
// multiplying by s (b s + k): s [(J s^2 + b s + k)(M s^2 + (c + b) s + k) - (b s + k)^2] + (b s + k)(D s^2 + P s + I).
Poly sea_pid_characteristic(const JointPlant& j, double m, const sim::PidGains& g) {
  const double k = j.sea.stiffness_nm_per_rad, b = j.sea.damping_nms_per_rad, c = j.link_damping_nms_per_rad;
  const Poly spring = {b, k};
  const Poly open = plus(times({j.sea.rotor_inertia_kgm2, b, k}, {m, c + b, k}), times(spring, spring), -1.0);
  return plus(times({1.0, 0.0}, open), times(spring, {g.d, g.p, g.i}));
}

JointPlant rigid(double inertia_kgm2, double damping_nms_per_rad) {
  JointPlant j;
  j.joint = "rigid";
  j.sea.stiffness_nm_per_rad = 0.0;
  j.link_damping_nms_per_rad = damping_nms_per_rad;
  j.link_inertia_min_kgm2 = j.link_inertia_max_kgm2 = inertia_kgm2;
  return j;
}

TEST(GainRule, RootsOfAPolynomialOfKnownRoots) {
  // (s + 1)(s + 2)(s^2 + 2 s + 5): -1, -2, -1 +- 2i.
  const std::vector<std::complex<double>> roots = polynomial_roots(times(times({1, 1}, {1, 2}), {1, 2, 5}));
  ASSERT_EQ(roots.size(), 4u);
  for (const std::complex<double> want : {std::complex<double>(-1, 0), {-2, 0}, {-1, 2}, {-1, -2}}) {
    double nearest = 1e300;
    for (const auto& r : roots) nearest = std::min(nearest, std::abs(r - want));
    EXPECT_LT(nearest, 1e-9) << want;
  }
}

// M s^2 + (c + D) s + P: the slowest pole is fastest, -sqrt(P / M), at critical damping.
TEST(GainRule, RigidJointGetsCriticalDampingAndItsDoublePole) {
  const double m = 0.8, c = 0.5, p = 60.0;
  const RuleGains g = design_position_gains(rigid(m, c), p);
  EXPECT_NEAR(g.gains.d, 2.0 * std::sqrt(p * m) - c, 1e-6 * g.gains.d);
  EXPECT_NEAR(g.slowest_pd_pole_per_s, std::sqrt(p / m), 1e-3 * std::sqrt(p / m));
  EXPECT_DOUBLE_EQ(g.gains.p, p);
  EXPECT_DOUBLE_EQ(g.gains.i, kRuleIntegralPerP * p);
  EXPECT_GE(g.min_damping_ratio, kRuleMinDampingRatio);
}

// M s^3 + (c + D) s^2 + P s + I with D = 2 sqrt(P M) - c and I = 2 P: Routh-Hurwitz gives stable
// iff 2 sqrt(P M) P > 2 P M, i.e. P > M. Above: accepted and stable; below: refused.
TEST(GainRule, IntegralIsAcceptedExactlyWhereRouthHurwitzSaysStable) {
  const double m = 0.8, c = 0.05;
  const RuleGains stable = design_position_gains(rigid(m, c), 1.2 * m);
  EXPECT_GT(stable.slowest_pid_pole_per_s, 0.0);
  EXPECT_TRUE(hurwitz_stable({m, c + stable.gains.d, stable.gains.p, stable.gains.i}));
  EXPECT_THROW(design_position_gains(rigid(m, c), 0.8 * m), ConfigError);
  const double p = 0.8 * m;  // the checker itself says unstable where the rule refuses
  EXPECT_FALSE(hurwitz_stable({m, 2.0 * std::sqrt(p * m), p, kRuleIntegralPerP * p}));
}

// The compliance experiment's six scales on the shipped arm: every joint's PID stable at both
// ends of its inertia range (Routh-Hurwitz, the polynomial above), its PD poles damped >= 0.3.
TEST(GainRule, EveryScaledGainSetOfTheShippedArmIsStable) {
  const std::string tasks = std::string(PURKINJE_SOURCE_DIR) + "/config/tasks/";
  const std::vector<JointPlant> plants =
      rule_joint_plants(load_task(tasks + "circle.yaml"), load_task(tasks + "eight.yaml"));
  ASSERT_EQ(plants.size(), 7u);
  for (double s : {1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125})
    for (const JointPlant& j : plants) {
      ASSERT_GT(j.sea.stiffness_nm_per_rad, 0.0) << j.joint;
      ASSERT_LE(j.link_inertia_min_kgm2, j.link_inertia_max_kgm2) << j.joint;
      const RuleGains g = design_position_gains(j, s * sim::default_position_gains(j.joint).p);
      for (double m : {j.link_inertia_min_kgm2, j.link_inertia_max_kgm2}) {
        EXPECT_TRUE(hurwitz_stable(sea_pid_characteristic(j, m, g.gains))) << j.joint << " x" << s << " M " << m;
        for (const std::complex<double>& pole : closed_loop_poles(j, m, {g.gains.p, 0.0, g.gains.d}))
          EXPECT_GE(-pole.real() / std::abs(pole), kRuleMinDampingRatio - 1e-9) << j.joint << " x" << s;
      }
    }
}

}  // namespace
}  // namespace purkinje::app
