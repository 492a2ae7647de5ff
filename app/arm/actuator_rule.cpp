#include "arm/actuator_rule.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "purkinje/types/error.hpp"

namespace purkinje::app {
namespace {

// The rule's objective at P, or nothing where the rule refuses every D.
std::optional<RuleGains> rule_at(const JointPlant& plant, double p) {
  try {
    return design_position_gains(plant, p);
  } catch (const ConfigError&) {
    return std::nullopt;
  }
}

}  // namespace

double rotor_mode_hz(std::size_t index, std::size_t dof) {
  return dof >= 4 && index + 3 >= dof ? kWristRotorModeHz : kRotorModeHz;
}

sim::SeaParams sea_for_stiffness(double k, double mode_hz) {
  if (k <= 0.0) return {0.0, 0.0, 0.0};
  const double w = 2.0 * std::numbers::pi * mode_hz;
  const double rotor = k / (w * w);
  return {k, rotor, 2.0 * kSpringDampingRatio * std::sqrt(k * rotor)};
}

RuleGains choose_position_gains(const JointPlant& plant, double effort_nm, double loop_rate_hz) {
  const double pole_cap = kPoleToLoopRateRatio * 2.0 * std::numbers::pi * loop_rate_hz;
  const double ceiling =
      std::max(1.0, std::min(effort_nm / kFullEffortErrorRad, plant.link_inertia_min_kgm2 * pole_cap * pole_cap));
  // Up a log grid from 1 to the first P the rule refuses after one it accepts: the edge.
  constexpr int kGrid = 64;
  const double step = std::log(ceiling) / kGrid;
  double accepted = 0.0, refused = 0.0;
  for (int i = 0; i <= kGrid; ++i) {
    const double p = std::exp(i * step);
    if (rule_at(plant, p)) accepted = p;
    else if (accepted > 0.0) {
      refused = p;
      break;
    }
  }
  if (accepted == 0.0)
    throw ConfigError("position gains for " + plant.joint + ": no P in [1, " + std::to_string(ceiling) +
                      "] N m/rad has gains the rule accepts (every pole damped zeta >= 0.3, the PID stable)");
  if (refused == 0.0) return *rule_at(plant, accepted);  // the ceiling bounds it (a rigid joint)
  for (int i = 0; i < 16; ++i) {  // the grid's 14 % step halved 16 times: the edge to 2e-6
    const double mid = std::sqrt(accepted * refused);
    (rule_at(plant, mid) ? accepted : refused) = mid;
  }
  // Half the edge: past a few hundred N m/rad the slowest pole hardly moves with P (a plateau),
  // and the factor keeps zeta >= 0.3 when the link's inertia differs from the model's.
  for (double p = kEdgeMargin * accepted; p >= 1.0; p *= kEdgeMargin)
    if (std::optional<RuleGains> g = rule_at(plant, p)) return *g;
  return *rule_at(plant, accepted);
}

}  // namespace purkinje::app
