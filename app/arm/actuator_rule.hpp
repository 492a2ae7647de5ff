// The rules `purkinje arm init` picks an arm's unknowns by, as Baxter's were picked
// (sim/arm_config.hpp SeaParams, sim::default_position_gains): a rotor and a spring damper that
// put the rotor-on-spring mode at 21 Hz (25 Hz on a 3-joint wrist), damped zeta = 0.35; and the
// position PID's P at half the largest P the gain rule accepts.
#pragma once

#include <cstddef>

#include "experiment/gain_rule.hpp"
#include "purkinje/sim/arm_config.hpp"

namespace purkinje::app {

inline constexpr double kRotorModeHz = 21.0;       // Baxter's shoulder and elbow
inline constexpr double kWristRotorModeHz = 25.0;  // Baxter's wrist: the last three joints
inline constexpr double kSpringDampingRatio = 0.35;
// The P search's ceiling: a 0.01 rad error asks the joint's full effort...
inline constexpr double kFullEffortErrorRad = 0.01;
// ...and the rigid link's PD pole sqrt(P / M) stays below 1/20 of the loop's rate (rad/s).
inline constexpr double kPoleToLoopRateRatio = 1.0 / 20.0;
inline constexpr double kEdgeMargin = 0.5;

// The mode frequency of joint `index` of `dof`: the last three joints of a chain of four or more are a wrist.
double rotor_mode_hz(std::size_t index, std::size_t dof);

// J_r = k / (2 pi f)^2, b = 2 zeta sqrt(k J_r); stiffness 0 (rigid): {0, 0, 0}.
sim::SeaParams sea_for_stiffness(double stiffness_nm_per_rad, double mode_hz);

// The P the rule's gains (design_position_gains: D puts the slowest PD pole furthest left with
// every pole damped zeta >= 0.3; I = 2 P) are designed at: half the largest P the rule accepts
// (the edge, where a pole's damping reaches 0.3), or the ceiling (the two bounds above, on M's
// smallest value) when that comes first, as on a rigid joint. Throws ConfigError when no P in
// [1, ceiling] has gains the rule accepts.
RuleGains choose_position_gains(const JointPlant& plant, double effort_nm, double loop_rate_hz);

}  // namespace purkinje::app
