// A recorded joint trajectory with its measured torques, read from the layout of the
// real-Baxter dataset (EduardoRosLab/Baxter_Dynamic_Model): a header line naming
// ang_<joint>, vel_<joint>, torq_<joint> for each URDF joint (ang_left_s0 ...), then one
// sample per line.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "purkinje/types/joint_types.hpp"

namespace purkinje::sim {

struct DynamicsRecording {
  std::string path;
  double sample_period_s = 0.0;
  std::string sample_period_source;   // how the period was found, for the report
  std::vector<std::string> joints;    // the names asked for, the order of the entries below
  std::vector<JointVector> q, qdot, torque;  // rad, rad/s, N m; one per sample
  std::vector<std::size_t> lines;            // each sample's line in the file
};

// Columns may be separated by blanks or commas. The sample period comes from a time
// column (time, time_s or t, in seconds: median step, every step within +-50% of it);
// the dataset has none, so without one it is estimated from the positions and velocities
// (least squares of q[k+1] - q[k-1] = 2 dt qdot[k]) and snapped to the nearest common
// logging rate (..., 50, 60, 100, 125, 200, 250, ... Hz) within 5%.
// Throws RecordingError naming the file, line and column of a problem.
DynamicsRecording read_arm_recording_csv(const std::string& path, const std::vector<std::string>& joint_names);
// Baxter's left arm by short names (s0 ... w2): the columns of "left_" + name.
DynamicsRecording read_recording_csv(const std::string& path,
                                     const std::vector<std::string>& joint_short_names);

// The shift L (|L| <= max_lag) at which the velocity column best matches the angles'
// central difference, qdot[k] ~ dq/dt at sample k - L, in the least-squares sense over
// all joints. The dataset's velocities (and torques) trail its angles by about one sample.
int estimate_velocity_lag_samples(const DynamicsRecording& recording, int max_lag = 5);

}  // namespace purkinje::sim
