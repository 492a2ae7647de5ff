// The move to the trajectory's start before the first trial on a real (or DDS) arm: a
// position-mode cosine ramp from where the arm is, then a hold while it settles. The
// simulated arm needs none: it is reset to the start pose.
#pragma once

#include <cstdint>

#include "purkinje/plugin_api/controller_interface.hpp"

namespace purkinje::app {

// Ramp time so no joint exceeds max_speed_rad_s: a cosine ramp over T peaks at pi d / (2 T).
double approach_ramp_s(const JointState& from, const JointVector& to_rad, double max_speed_rad_s);

class StartApproach final : public Controller {
 public:
  StartApproach(const JointVector& target_rad, double ramp_s) : target_rad_(target_rad), ramp_s_(ramp_s) {}

  const char* name() const noexcept override { return "start-approach"; }
  CommandMode claimed_interface() const noexcept override { return CommandMode::kPosition; }
  void configure(const ControllerConfig& config) override { dof_ = config.dof; }
  Status activate(const JointState& state, const JointCommand& last_command) noexcept override;
  Status update(const UpdateInput& input, JointCommand& command) noexcept override;
  void deactivate() noexcept override {}
  void cleanup() override {}

 private:
  JointVector target_rad_;
  JointVector from_rad_{};
  double ramp_s_;
  std::size_t dof_ = 0;
  std::uint64_t ticks_ = 0;
};

}  // namespace purkinje::app
