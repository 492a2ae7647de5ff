#include "experiment/gain_rule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "purkinje/types/error.hpp"

namespace purkinje::app {

namespace {

using Poly = std::vector<double>;  // highest power first

Poly multiply(const Poly& a, const Poly& b) {
  Poly r(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

Poly add(Poly a, Poly b) {
  if (a.size() < b.size()) std::swap(a, b);
  for (std::size_t i = 0; i < b.size(); ++i) a[a.size() - b.size() + i] += b[i];
  return a;
}

std::complex<double> evaluate(const std::vector<std::complex<double>>& monic, std::complex<double> x) {
  std::complex<double> v = 0.0;
  for (const auto& c : monic) v = v * x + c;
  return v;
}

// rotor: (J_r s^2 + b s + k) theta = tau + (b s + k) q; link: (M s^2 + (c + b) s + k) q = (b s + k) theta;
// tau = (P + I / s)(r - q) - D s q. Times s: s (A C - B^2) + B (D s^2 + P s + I); with I = 0, A C - B^2 + B (D s + P).
Poly characteristic(const JointPlant& j, double m, const sim::PidGains& g) {
  const double c = j.link_damping_nms_per_rad;
  if (j.sea.stiffness_nm_per_rad <= 0.0) {  // rigid: the torque acts on the link
    if (g.i == 0.0) return {m, c + g.d, g.p};
    return {m, c + g.d, g.p, g.i};
  }
  const double k = j.sea.stiffness_nm_per_rad, b = j.sea.damping_nms_per_rad;
  const Poly a = {j.sea.rotor_inertia_kgm2, b, k}, bs = {b, k}, cs = {m, c + b, k};
  Poly ac_b2 = multiply(a, cs);
  const Poly b2 = multiply(bs, bs);
  for (std::size_t i = 0; i < b2.size(); ++i) ac_b2[ac_b2.size() - b2.size() + i] -= b2[i];
  if (g.i == 0.0) return add(ac_b2, multiply(bs, {g.d, g.p}));
  return add(multiply({1.0, 0.0}, ac_b2), multiply(bs, {g.d, g.p, g.i}));
}

struct PoleSummary {
  double slowest_per_s = std::numeric_limits<double>::infinity();  // min -Re
  double min_damping_ratio = 1.0;
};

PoleSummary summarise(const JointPlant& j, const sim::PidGains& g) {
  PoleSummary s;
  for (double m : {j.link_inertia_min_kgm2, j.link_inertia_max_kgm2})
    for (const std::complex<double>& pole : closed_loop_poles(j, m, g)) {
      s.slowest_per_s = std::min(s.slowest_per_s, -pole.real());
      s.min_damping_ratio = std::min(s.min_damping_ratio, -pole.real() / std::abs(pole));
    }
  return s;
}

// The rule's objective at D: the slowest PD pole's decay rate, or -inf where a pole is damped below 0.3.
double objective(const JointPlant& j, double p, double d) {
  const PoleSummary s = summarise(j, {p, 0.0, d});
  return s.min_damping_ratio >= kRuleMinDampingRatio ? s.slowest_per_s : -std::numeric_limits<double>::infinity();
}

}  // namespace

std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& c) {
  const std::size_t n = c.size() - 1;
  std::vector<std::complex<double>> monic(c.size());
  double bound = 0.0;  // Cauchy: every root lies within 1 + max |c_i / c_0|
  for (std::size_t i = 0; i < c.size(); ++i) {
    monic[i] = c[i] / c[0];
    if (i > 0) bound = std::max(bound, std::abs(c[i] / c[0]));
  }
  std::vector<std::complex<double>> z(n);
  const std::complex<double> seed(0.4, 0.9);
  for (std::size_t i = 0; i < n; ++i) z[i] = std::pow(seed, static_cast<double>(i)) * (0.5 * (1.0 + bound));
  for (int iteration = 0; iteration < 500; ++iteration) {
    double moved = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      std::complex<double> denominator = 1.0;
      for (std::size_t k = 0; k < n; ++k)
        if (k != i) denominator *= z[i] - z[k];
      const std::complex<double> step = evaluate(monic, z[i]) / denominator;
      z[i] -= step;
      moved = std::max(moved, std::abs(step) / std::max(1.0, std::abs(z[i])));
    }
    if (moved < 1e-13) break;
  }
  return z;
}

std::vector<std::complex<double>> closed_loop_poles(const JointPlant& plant, double link_inertia_kgm2,
                                                    const sim::PidGains& gains) {
  return polynomial_roots(characteristic(plant, link_inertia_kgm2, gains));
}

RuleGains design_position_gains(const JointPlant& j, double p) {
  // D over six decades around the rigid link's critical damping 2 sqrt(P M), then refined.
  const double d_critical = 2.0 * std::sqrt(p * j.link_inertia_max_kgm2);
  constexpr int kGrid = 600;
  double best_d = 0.0, best = objective(j, p, 0.0);
  for (int i = 0; i <= kGrid; ++i) {
    const double d = d_critical * std::pow(10.0, -4.0 + 5.0 * i / kGrid);
    const double f = objective(j, p, d);
    if (f > best) best = f, best_d = d;
  }
  if (!std::isfinite(best))
    throw ConfigError("position gains for " + j.joint + " at P = " + std::to_string(p) +
                      " N m/rad: no D damps every pole to zeta >= 0.3 (the gain rule)");
  // Golden section between the grid's neighbours of the best point.
  double lo = best_d / std::pow(10.0, 5.0 / kGrid), hi = best_d * std::pow(10.0, 5.0 / kGrid);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 60; ++i) {
    const double a = hi - r * (hi - lo), b = lo + r * (hi - lo);
    if (objective(j, p, a) >= objective(j, p, b)) hi = b;
    else lo = a;
  }
  const double refined = 0.5 * (lo + hi);
  if (objective(j, p, refined) >= best) best_d = refined;

  RuleGains out;
  out.gains = {p, kRuleIntegralPerP * p, best_d};
  const PoleSummary pd = summarise(j, {p, 0.0, best_d});
  out.slowest_pd_pole_per_s = pd.slowest_per_s;
  out.min_damping_ratio = pd.min_damping_ratio;
  out.slowest_pid_pole_per_s = summarise(j, out.gains).slowest_per_s;
  if (!(out.slowest_pid_pole_per_s > 0.0))
    throw ConfigError("position gains for " + j.joint + " at P = " + std::to_string(p) +
                      " N m/rad: the PID with I = 2 P is unstable (slowest pole " +
                      std::to_string(-out.slowest_pid_pole_per_s) + " /s)");
  return out;
}

}  // namespace purkinje::app
