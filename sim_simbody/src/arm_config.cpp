#include "purkinje/sim/arm_config.hpp"

#include <cmath>

namespace purkinje::sim {
namespace {

std::string suffix2(const std::string& name) {
  return name.size() >= 2 ? name.substr(name.size() - 2) : name;
}

}  // namespace

SeaParams default_sea_params(const std::string& joint_name) {
  const std::string s = suffix2(joint_name);
  if (s == "w0" || s == "w1" || s == "w2") return {250.0, 0.01, 1.0};
  return {843.0, 0.05, 5.0};
}

PidGains gazebo_position_gains(const std::string& joint_name) {
  const std::string s = suffix2(joint_name);
  if (s == "s0") return {700.0, 0.01, 25.0};
  if (s == "s1") return {10000.0, 100.0, 100.0};
  if (s == "e0") return {4500.0, 35.0, 1.0};
  if (s == "e1") return {5500.0, 60.0, 2.0};
  if (s == "w0") return {1000.0, 30.0, 0.01};
  if (s == "w1") return {900.0, 0.1, 0.01};
  if (s == "w2") return {1000.0, 0.1, 0.01};
  return {};
}

// Chosen on the linearised joint (rotor J_r, spring k, damper b, link inertia over the
// workspace's range): the P, D pair that places the slowest pole furthest left with
// every pole damped zeta >= 0.3, then I = 2 P (an integral pole near -2 rad/s).
PidGains default_position_gains(const std::string& joint_name) {
  const std::string s = suffix2(joint_name);
  if (s == "s0") return {1700.0, 3400.0, 50.0};
  if (s == "s1") return {1200.0, 2400.0, 39.0};
  if (s == "e0") return {210.0, 420.0, 8.0};
  if (s == "e1") return {860.0, 1720.0, 13.5};
  if (s == "w0") return {47.0, 94.0, 0.86};
  if (s == "w1") return {59.0, 118.0, 0.86};
  if (s == "w2") return {60.0, 120.0, 0.86};
  return {};
}

std::string inertial_inconsistency(const Inertial& inertial) {
  const auto& I = inertial.inertia_com_kgm2;
  for (const double v : {inertial.mass_kg, inertial.com_m[0], inertial.com_m[1], inertial.com_m[2], I[0], I[1], I[2],
                         I[3], I[4], I[5]})
    if (!std::isfinite(v)) return "every value must be a finite number";
  if (!(inertial.mass_kg > 0.0)) return "the mass must be > 0 kg";
  // Sigma = 1/2 tr(I) 1 - I is the mass's second moment about the COM: a body's is positive
  // definite, and its eigenvalues s_k give the principal moments s_a + s_b. Sylvester's test.
  const double half_trace = 0.5 * (I[0] + I[1] + I[2]);
  const double sxx = half_trace - I[0], syy = half_trace - I[1], szz = half_trace - I[2];
  const double sxy = -I[3], sxz = -I[4], syz = -I[5];
  const double minor2 = sxx * syy - sxy * sxy;
  const double minor3 = sxx * (syy * szz - syz * syz) - sxy * (sxy * szz - syz * sxz) + sxz * (sxy * syz - syy * sxz);
  if (!(sxx > 0.0 && minor2 > 0.0 && minor3 > 0.0))
    return "the inertia about the COM must be positive definite with each principal moment below the sum of "
           "the other two (triangle inequalities)";
  return {};
}

}  // namespace purkinje::sim
