// The rule `sim::default_position_gains` was chosen by, as code, so the position PID can be
// had at any stiffness: per joint, the joint linearised (rotor J_r on a spring k with damper b,
// the link's own inertia M over the poses of the workspace, URDF link damping c), a PD on the
// link angle on the rotor: at a given P, the D that places the slowest pole furthest left with
// every pole damped zeta >= 0.3 at both ends of M's range; then I = 2 P. The closed loop
// with I must be stable at both ends, or the gains are refused. Off-RT, at plan time.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "purkinje/sim/arm_config.hpp"

namespace purkinje::app {

struct JointPlant {
  std::string joint;
  sim::SeaParams sea;                 // stiffness 0: a rigid joint
  double link_damping_nms_per_rad = 0.0;
  double link_inertia_min_kgm2 = 0.0;  // M_jj(q) over the poses
  double link_inertia_max_kgm2 = 0.0;
};

inline constexpr double kRuleMinDampingRatio = 0.3;
inline constexpr double kRuleIntegralPerP = 2.0;  // I = 2 P: an integral pole near -2 rad/s

struct RuleGains {
  sim::PidGains gains;
  double slowest_pd_pole_per_s = 0.0;   // the rule's objective: min over poles of -Re(pole), PD loop
  double min_damping_ratio = 0.0;       // over the PD loop's poles, both inertias
  double slowest_pid_pole_per_s = 0.0;  // with I: min -Re(pole); > 0: stable
};

// Roots of c[0] x^n + ... + c[n] (Durand-Kerner, polished); c[0] != 0.
std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& coefficients_highest_first);

// The characteristic polynomial's roots of the joint under the PID at link inertia M (I = 0: the PD loop).
std::vector<std::complex<double>> closed_loop_poles(const JointPlant& plant, double link_inertia_kgm2,
                                                    const sim::PidGains& gains);

// The rule at this P. Throws std::logic_error when no D meets zeta >= 0.3 or the PID is unstable.
RuleGains design_position_gains(const JointPlant& plant, double p_nm_per_rad);

}  // namespace purkinje::app
