#include "joint_state_matching.hpp"

#include <cmath>
#include <cstring>

namespace purkinje::hal::detail {

MatchResult match_joint_state(const sensor_msgs_msg_dds__JointState_& sample,
                              const std::vector<std::string>& joint_names, double last_stamp_s,
                              JointState& out) noexcept {
  MatchResult result;
  const std::uint32_t count = sample.name._length;
  if (sample.position._length != count || sample.velocity._length != count || sample.effort._length != count ||
      sample.header.stamp.nanosec >= 1'000'000'000u) {
    result.verdict = SampleVerdict::kWrongSize;
    return result;
  }

  // Wire index of each configured joint; names not configured are counted, not used.
  std::array<std::uint32_t, kMaxJoints> wire_index{};
  std::array<bool, kMaxJoints> found{};
  for (std::uint32_t i = 0; i < count; ++i) {
    const char* name = sample.name._buffer[i];
    bool known = false;
    for (std::size_t j = 0; j < joint_names.size(); ++j) {
      if (name != nullptr && std::strcmp(name, joint_names[j].c_str()) == 0) {
        if (!found[j]) wire_index[j] = i;
        found[j] = known = true;
        break;
      }
    }
    if (!known) ++result.unknown_names;
  }
  for (std::size_t j = 0; j < joint_names.size(); ++j) {
    if (!found[j]) {
      result.verdict = SampleVerdict::kMissingJoint;
      return result;
    }
  }

  JointState state;
  state.dof = joint_names.size();
  for (std::size_t j = 0; j < state.dof; ++j) {
    const std::uint32_t i = wire_index[j];
    state.position_rad[j] = sample.position._buffer[i];
    state.velocity_rad_s[j] = sample.velocity._buffer[i];
    state.effort_nm[j] = sample.effort._buffer[i];
    if (!(std::isfinite(state.position_rad[j]) && std::isfinite(state.velocity_rad_s[j]) &&
          std::isfinite(state.effort_nm[j]))) {
      result.verdict = SampleVerdict::kNonFinite;
      return result;
    }
  }
  state.stamp_s = static_cast<double>(sample.header.stamp.sec) + 1e-9 * static_cast<double>(sample.header.stamp.nanosec);
  if (!(state.stamp_s > last_stamp_s)) {
    result.verdict = SampleVerdict::kOldStamp;
    return result;
  }
  out = state;
  return result;
}

}  // namespace purkinje::hal::detail
