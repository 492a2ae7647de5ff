// The 7-joint mock arm (Baxter's left: its joint names and effort limits) the allocation tests
// run the shipped plugins on, at 500 Hz, and the ControllerConfig that matches it.
#pragma once

#include <string>
#include <vector>

#include "purkinje/hal/mock_hardware.hpp"
#include "purkinje/plugin_api/controller_interface.hpp"

namespace purkinje::test {

inline constexpr double kBaxterRateHz = 500.0;
inline const std::vector<std::string> kBaxterJoints = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
inline constexpr JointVector kBaxterEffortLimitNm = {50, 50, 50, 50, 15, 15, 15};  // Baxter's joint effort limits

inline hal::MockHardware make_baxter_mock() {
  return hal::MockHardware(kBaxterJoints.size(), kBaxterJoints, kBaxterEffortLimitNm, true,
                           {CommandMode::kPosition, CommandMode::kTorque}, 1.0 / kBaxterRateHz);
}

inline ControllerConfig baxter_controller_config() {
  ControllerConfig config;
  config.dof = kBaxterJoints.size();
  config.period_s = 1.0 / kBaxterRateHz;
  config.joint_names = kBaxterJoints;
  config.effort_limit_nm = kBaxterEffortLimitNm;
  return config;
}

}  // namespace purkinje::test
