// How well the simulated arm's inverse dynamics explains torques recorded on the real
// arm: per joint, the RMS error and correlation of tau_ID(q, qdot, qddot) against the
// recorded torque, pooled over recordings, with and without the model's corrections.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "purkinje/sim/acceleration_estimate.hpp"
#include "purkinje/sim/arm_config.hpp"
#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/dynamics_recording.hpp"

namespace purkinje::sim {

struct JointFit {
  double rms_nm = 0.0;   // RMS of (model - recorded)
  double rms_pct = 0.0;  // rms_nm as % of the recorded torque's RMS
  double corr = 0.0;     // Pearson correlation of model and recorded torque
  // rms_pct and corr are NaN where undefined (a recorded torque of zero RMS or variance).
};

struct ValidationReport {
  double sample_period_s = 0.0;
  std::vector<std::string> joints;                // short names, s0 .. w2
  std::vector<JointFit> with_corrections;         // the model as configured (`spring`)
  std::vector<JointFit> without_corrections;      // bare URDF
  std::vector<double> recorded_rms_nm;            // per joint, the scale of rms_pct
  std::size_t samples = 0;                        // pooled, after edge trimming
  std::vector<std::string> files;
  std::vector<int> velocity_lag_samples;          // per file, the shift applied to the angles
  bool assist_spring_enabled = false;             // in with_corrections
  AccelerationFilter filter;
};

struct ValidationOptions {
  AccelerationFilter filter;
  // Compare torque[k] and qdot[k] with q[k - L], L from estimate_velocity_lag_samples:
  // a torque logged with the velocity belongs to the pose the velocity belongs to.
  bool align_velocity_lag = true;
};

// The samples of one recording a model is compared on: the angles shifted to the velocity's
// time, the velocity low-passed (zero phase) and its central difference, the ends trimmed.
struct MotionSamples {
  std::vector<JointVector> q, qdot, qddot, torque;
  int velocity_lag_samples = 0;  // the shift applied to the angles
};
// Throws RecordingError when the recording keeps no samples after the edge trim.
MotionSamples prepare_motion(const DynamicsRecording& recording, const ValidationOptions& options = {});

// Every recording names the same joints and shares one sample period; throws RecordingError otherwise.
void check_compatible(const std::vector<DynamicsRecording>& recordings);

// One joint's modelled torque against the recorded one, sample by sample.
JointFit score_joint(const std::vector<double>& model, const std::vector<double>& recorded);
// Per joint, model.inverse_dynamics_nm against the recorded torque, pooled over the samples.
std::vector<JointFit> score_model(const ArmModel& model, const std::vector<MotionSamples>& samples);
// Per joint, the recorded torque's RMS over the samples (the scale of JointFit::rms_pct).
std::vector<double> recorded_rms_nm(const std::vector<MotionSamples>& samples, std::size_t dof);

// Joints of the dataset, in URDF order; the URDF names are "left_" + these.
std::vector<std::string> baxter_left_arm_joints();
inline constexpr const char* kBaxterLeftArmBaseLink = "left_arm_mount";

// Throws RecordingError for an empty list, recordings whose joints or sample periods
// differ, or recordings too short to keep samples after the edge trim; UrdfError for the URDF.
ValidationReport validate_dynamics(const std::vector<DynamicsRecording>& recordings,
                                   const std::string& urdf_path, const AssistSpring& spring,
                                   const ValidationOptions& options = {});

// Per joint: RMS error, % of recorded RMS, correlation, for both variants.
std::string format_table(const ValidationReport& report);
// One JSON object; "joints" holds the model as configured.
std::string format_json(const ValidationReport& report);

}  // namespace purkinje::sim
