// The desired joint trajectory of a task: the authors' text files, one sample per line.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "purkinje/plugin_api/controller_interface.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::app {

// Baxter's left arm, the shipped tasks' arm: its joints.
inline constexpr std::size_t kArmDof = 7;
// Short names in the files' column order (Baxter's left arm).
inline const std::vector<std::string> kJointShortNames = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
// The paper's MAE averages s0..w1; w2 is held, not learned.
inline constexpr std::size_t kMaeJoints = 6;

struct TaskConfig;

// A line of one sample: 8 numbers of at most 25 characters each and their blanks fit 200 bytes;
// 4096 leaves room for any spacing while bounding what one line can make the reader hold.
inline constexpr std::size_t kMaxSampleLineBytes = 4096;
// Samples read when the caller names no count: the task's largest trial (samples_per_trial).
inline constexpr std::size_t kMaxJointSamples = 1'000'000;

// Whitespace-separated numbers, exactly `columns` per line; blank lines are skipped; reading
// stops after `max_samples` rows. Throws ConfigError naming the file and line on a wrong column
// count, a non-number, NaN/Inf, a line past kMaxSampleLineBytes, fewer than `min_samples`
// lines, or a path that is not a regular file (a FIFO would block, a device never end).
// `line_numbers`, if given, gets each row's line.
std::vector<JointVector> load_joint_samples(const std::string& path, std::size_t columns, std::size_t min_samples,
                                            std::vector<std::size_t>* line_numbers = nullptr,
                                            std::size_t max_samples = kMaxJointSamples);

struct Trajectory {
  std::size_t dof = kArmDof;
  double sample_period_s = 0.002;
  std::size_t samples_per_segment = 0;
  std::vector<JointReference> samples;  // segments back to back
  std::vector<std::size_t> position_line;  // each sample's line in the position file (1-based)

  std::size_t segments() const { return samples_per_segment == 0 ? 0 : samples.size() / samples_per_segment; }
  const JointReference& sample(std::size_t segment, std::size_t index) const {
    return samples[segment * samples_per_segment + index];
  }
};

// Finite differences within each segment (central inside, one-sided at the ends), so a
// segment boundary (a different reaching movement) never produces a spike.
std::vector<JointVector> differentiate(const std::vector<JointVector>& x, std::size_t segment_length,
                                       double period_s, std::size_t dof);

// `dof` columns a line: one per joint of the task's arm (task.arm.joints.size()). Velocity file
// optional (empty path): then velocity by finite differences; acceleration always so.
Trajectory make_trajectory(const std::string& position_path, const std::string& velocity_path,
                           double sample_period_s, std::size_t samples_per_segment, std::size_t segments,
                           std::size_t dof);

// The paper's circle and eight, run on the real Baxter, step e1 at 1.79 rad/s: 1.19 x the
// URDF's 1.5 rad/s, so the URDF figure is nominal. Above this multiple (a jump: a corrupt
// line, degrees read as radians) a trajectory is refused.
inline constexpr double kVelocityLimitRejectRatio = 1.5;

// Steps within a segment, |q[k+1] - q[k]| / period, against each joint's velocity limit
// (<= 0: none). Throws ConfigError naming file:line, the joint, the step and the limit when
// one exceeds kVelocityLimitRejectRatio x its limit.
void check_velocity_limits(const Trajectory& trajectory, const std::string& position_path,
                           const std::vector<std::string>& joint_names,
                           const std::vector<double>& velocity_limit_rad_s);
// How far inside each joint's URDF <limit lower/upper> every sample must stay. The arm tracks
// the trajectory with an error: before learning, the paper's cerebellar controller is off by
// 0.115-0.165 rad on average (Tables III-IV, initial stage) and the factory position control by
// 0.077 rad (circle), so a desired position within 0.1 rad of a limit drives the arm into it.
// The paper's own tasks keep at least 0.64 rad away (e1's lower limit, the circle).
inline constexpr double kPositionLimitMarginRad = 0.1;

// Every sample against [lower + kPositionLimitMarginRad, upper - kPositionLimitMarginRad] per
// joint. Throws ConfigError naming file:line, the joint, the value and the limit.
void check_position_limits(const Trajectory& trajectory, const std::string& position_path,
                           const std::vector<std::string>& joint_names, const std::vector<double>& lower_rad,
                           const std::vector<double>& upper_rad);
// Both checks with the task's URDF <limit> (a bad URDF: ConfigError). A build without the
// simulator has no URDF reader: it checks nothing.
void check_joint_limits(const Trajectory& trajectory, const TaskConfig& task);

// The task's URDF <limit velocity> per joint, in the task's joint order. Throws ConfigError
// naming the arm file when the URDF cannot be read; empty in a build without the simulator.
std::vector<double> velocity_limits_rad_s(const TaskConfig& task);

// Min/max of desired q and qdot per joint over every sample of the task.
ReferenceEnvelope reference_envelope(const Trajectory& trajectory);

}  // namespace purkinje::app
