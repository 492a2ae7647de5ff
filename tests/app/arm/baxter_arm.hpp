// `arm init` on Baxter's left arm as the shipped arm file has it: the URDF's mount to its hand,
// the shipped springs.
#pragma once

#include <string>
#include <vector>

#include "arm/arm_init.hpp"

namespace purkinje::app::testing {

inline const std::string kBaxterUrdf = std::string(PURKINJE_SOURCE_DIR) + "/config/baxter/baxter.urdf";
inline const std::vector<double> kBaxterSprings = {843, 843, 843, 843, 250, 250, 250};  // the shipped arm's

inline ArmInitOptions baxter_arm_options(const std::string& out_path) {
  ArmInitOptions o;
  o.urdf_path = kBaxterUrdf;
  o.base_link = "left_arm_mount";
  o.tip_link = "left_hand";
  o.stiffness_nm_per_rad = kBaxterSprings;
  o.out_path = out_path;
  return o;
}

}  // namespace purkinje::app::testing
