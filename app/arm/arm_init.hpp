// `purkinje arm init URDF --base LINK --tip LINK [--sea K...|--rigid] --out arm.yaml`: an arm
// file (config/arm/*.yaml, what load_arm_config reads) for the chain between two links of any
// URDF: its joints, their limits, series springs as given, a rotor and damper for each spring
// and the position PID, both by the rules Baxter's were picked by (arm/actuator_rule.hpp).
#pragma once

#include <string>
#include <vector>

#include "experiment/gain_rule.hpp"
#include "purkinje/sim/arm_config.hpp"

namespace purkinje::app {

struct ArmInitOptions {
  std::string urdf_path;
  std::string base_link;
  std::string tip_link;
  std::vector<double> stiffness_nm_per_rad;  // one for all or one per joint; empty: rigid
  bool rigid = false;                        // --rigid: stiffness 0 on every joint
  std::string out_path;
};

// What the file says, before it is written.
struct ArmDraft {
  ArmInitOptions options;
  sim::Chain chain;
  std::vector<std::string> joints;
  std::vector<sim::SeaParams> sea;
  std::vector<double> rotor_mode_hz;
  std::vector<JointPlant> plants;            // the gain rule's joints, M over the poses below
  std::vector<sim::PidGains> gains;          // rounded as written
  std::vector<double> reference_pose_rad;    // the middle of each joint's limits
  std::size_t inertia_poses = 0;
};

inline constexpr double kArmInitLoopRateHz = 1000.0;  // the position PID's rate, as on Baxter

// Reads the chain and picks every value. Throws UrdfError (a chain the arm cannot be built on:
// unknown link, tip not below base, branch, continuous joint, missing inertial, zero mass, zero
// effort or velocity limit) or ConfigError (the stiffness list's length or values).
ArmDraft draft_arm(const ArmInitOptions& options);

// The arm file's text, every key commented; the URDF path relative to the file's folder.
std::string arm_yaml(const ArmDraft& draft);

// Writes the file and prints a line per joint; the exit code (errors reported on stderr).
int arm_init(const ArmInitOptions& options);

}  // namespace purkinje::app
