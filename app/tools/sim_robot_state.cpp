#include "tools/sim_robot_state.hpp"

#include <algorithm>
#include <cmath>

namespace purkinje::app {

hal::JointStateMessage robot_state_message(const JointState& state, const std::vector<std::string>& arm_joints,
                                           const std::vector<std::string>& published_joints, double stamp_s) {
  hal::JointStateMessage m;
  const double sec = std::floor(stamp_s);
  m.stamp_sec = static_cast<std::int32_t>(sec);
  m.stamp_nanosec = std::min(static_cast<std::uint32_t>(std::llround((stamp_s - sec) * 1e9)), 999'999'999u);
  m.name = published_joints.empty() ? arm_joints : published_joints;
  m.position.assign(m.name.size(), 0.0);
  m.velocity.assign(m.name.size(), 0.0);
  m.effort.assign(m.name.size(), 0.0);
  for (std::size_t i = 0; i < m.name.size(); ++i) {
    const auto at = std::find(arm_joints.begin(), arm_joints.end(), m.name[i]);
    if (at == arm_joints.end()) continue;
    const auto j = static_cast<std::size_t>(at - arm_joints.begin());
    m.position[i] = state.position_rad[j];
    m.velocity[i] = state.velocity_rad_s[j];
    m.effort[i] = state.effort_nm[j];
  }
  return m;
}

bool GravityCompensationSwitch::update(bool suppressed, bool& changed) {
  const bool now = enabled_ && !suppressed;
  changed = now != in_force_;
  if (changed && !now) ++suppressions_;
  in_force_ = now;
  return now;
}

}  // namespace purkinje::app
