// `purkinje trajectory circle|eight|targets --arm ARM.yaml ... --out DIR`: a task for any arm
// from the paper's hand paths (arm/cartesian_path.hpp), turned into joint space by inverse
// kinematics (arm/inverse_kinematics.hpp) from a start pose, the hand's orientation held, and
// checked as the run's trajectory reader will check it: DIR/<shape>_position.txt, _velocity.txt,
// _xyz.txt (the path) and DIR/<shape>.yaml (the task).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "arm/cartesian_path.hpp"

namespace purkinje::app {

struct TrajectoryOptions {
  std::string shape;                  // circle, eight, targets
  std::string arm_path;
  PathSpec path;
  std::string targets_path;
  std::vector<double> start_rad;      // empty: the middle of each joint's limits
  std::string out_dir;
};

// The IK's worst end-effector error the task may keep (m).
inline constexpr double kIkToleranceM = 1e-4;

struct JointPath {
  std::vector<std::vector<double>> position_rad;  // per sample, one per joint
  std::vector<std::vector<double>> velocity_rad_s;
  CartesianPath cartesian;
  double worst_position_error_m = 0.0;
  double worst_orientation_error_rad = 0.0;
};

// The joint path for the arm file's chain. Throws ConfigError naming the check that fails and
// where (sample, joint): the IK error past kIkToleranceM, a joint within the run's margin of its
// limit, a step past the velocity limit the run's reader enforces.
JointPath plan_joint_path(const TrajectoryOptions& options);

// Writes the files and prints what was checked; the exit code (errors reported on stderr).
int trajectory_command(const TrajectoryOptions& options);

}  // namespace purkinje::app
