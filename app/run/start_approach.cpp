#include "run/start_approach.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace purkinje::app {

double approach_ramp_s(const JointState& from, const JointVector& to_rad, double max_speed_rad_s) {
  double distance_rad = 0.0;
  for (std::size_t j = 0; j < from.dof; ++j) distance_rad = std::max(distance_rad, std::abs(to_rad[j] - from.position_rad[j]));
  return std::numbers::pi * distance_rad / (2.0 * max_speed_rad_s);
}

Status StartApproach::activate(const JointState& state, const JointCommand& /*last_command*/) noexcept {
  if (state.dof != dof_) return Status::error("start-approach: state dof differs from the configured dof");
  from_rad_ = state.position_rad;
  ticks_ = 0;
  return Status::ok();
}

Status StartApproach::update(const UpdateInput& input, JointCommand& command) noexcept {
  const double t_s = static_cast<double>(ticks_++) * input.period_s;
  const double s = t_s >= ramp_s_ ? 1.0 : 0.5 * (1.0 - std::cos(std::numbers::pi * t_s / ramp_s_));
  command.mode = CommandMode::kPosition;
  command.dof = dof_;
  for (std::size_t j = 0; j < dof_; ++j) command.position_rad[j] = from_rad_[j] + s * (target_rad_[j] - from_rad_[j]);
  return Status::ok();
}

}  // namespace purkinje::app
