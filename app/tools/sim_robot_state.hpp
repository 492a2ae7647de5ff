// What `purkinje sim-robot` does as a real Baxter does beyond stepping the arm: the full
// joint list at the robot's state rate, and its own gravity and S1-spring compensation on
// torque commands unless suppress_gravity_compensation is fed faster than 5 Hz.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "purkinje/hal/dds_config.hpp"
#include "purkinje/hal/dds_messages.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::app {

// The arm's state under `published_joints` (empty: the arm's joints); joints not the arm's
// are published at rest at zero, as a robot whose other limbs stand still.
hal::JointStateMessage robot_state_message(const JointState& state, const std::vector<std::string>& arm_joints,
                                           const std::vector<std::string>& published_joints, double stamp_s);

// Baxter's rule: compensation is on while enabled, unless a suppression arrived within the
// last kWindowS (its 5 Hz threshold). Reports each change once.
class GravityCompensationSwitch {
 public:
  static constexpr double kWindowS = 0.2;
  explicit GravityCompensationSwitch(bool enabled) : enabled_(enabled), in_force_(enabled) {}
  // `suppressed`: a suppression arrived within kWindowS. Returns whether compensation applies
  // now; `changed` is set on a transition.
  bool update(bool suppressed, bool& changed);
  std::uint64_t suppressions() const { return suppressions_; }

 private:
  bool enabled_;
  bool in_force_;
  std::uint64_t suppressions_ = 0;  // episodes of suppression
};

}  // namespace purkinje::app
