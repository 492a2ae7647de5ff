#include "purkinje/sim/dynamics_validation.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "purkinje/sim/arm_model.hpp"
#include "purkinje/sim/urdf_chain.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::sim {
namespace {

// Filtered velocity and its derivative, sample by sample, for one recording.
void estimate_motion(const DynamicsRecording& rec, const AccelerationFilter& filter,
                     std::vector<JointVector>& qdot, std::vector<JointVector>& qddot) {
  const std::size_t n = rec.qdot.size();
  const Biquad lowpass = butterworth_lowpass(filter.cutoff_hz, rec.sample_period_s);
  qdot.assign(n, JointVector{});
  qddot.assign(n, JointVector{});
  std::vector<double> column(n);
  for (std::size_t j = 0; j < rec.joints.size(); ++j) {
    for (std::size_t k = 0; k < n; ++k) column[k] = rec.qdot[k][j];
    const std::vector<double> smooth = filtfilt(lowpass, column);
    const std::vector<double> accel = central_difference(smooth, rec.sample_period_s);
    for (std::size_t k = 0; k < n; ++k) {
      qdot[k][j] = smooth[k];
      qddot[k][j] = accel[k];
    }
  }
}

}  // namespace

JointFit score_joint(const std::vector<double>& model, const std::vector<double>& recorded) {
  const double n = static_cast<double>(recorded.size());
  double mean_model = 0.0, mean_recorded = 0.0;
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    mean_model += model[k];
    mean_recorded += recorded[k];
  }
  mean_model /= n;
  mean_recorded /= n;
  double error_sq = 0.0, recorded_sq = 0.0, cov = 0.0, var_model = 0.0, var_recorded = 0.0;
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    const double dm = model[k] - mean_model, dr = recorded[k] - mean_recorded;
    error_sq += (model[k] - recorded[k]) * (model[k] - recorded[k]);
    recorded_sq += recorded[k] * recorded[k];
    cov += dm * dr;
    var_model += dm * dm;
    var_recorded += dr * dr;
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  JointFit f;
  f.rms_nm = std::sqrt(error_sq / n);
  f.rms_pct = recorded_sq > 0.0 ? 100.0 * f.rms_nm / std::sqrt(recorded_sq / n) : kNaN;
  f.corr = var_model > 0.0 && var_recorded > 0.0 ? cov / std::sqrt(var_model * var_recorded) : kNaN;
  return f;
}

void check_compatible(const std::vector<DynamicsRecording>& recordings) {
  const DynamicsRecording& first = recordings.front();
  for (const DynamicsRecording& rec : recordings) {
    if (rec.joints != first.joints)
      throw RecordingError(rec.path + ": joints differ from those of " + first.path +
                               " (every recording must name the same joints, same order)");
    if (std::abs(rec.sample_period_s - first.sample_period_s) > 0.01 * first.sample_period_s) {
      std::ostringstream what;
      what << rec.path << ": sample period " << rec.sample_period_s << " s differs from "
           << first.sample_period_s << " s of " << first.path
           << " (expected recordings at one rate)";
      throw RecordingError(what.str());
    }
  }
}

MotionSamples prepare_motion(const DynamicsRecording& rec, const ValidationOptions& options) {
  const AccelerationFilter& filter = options.filter;
  const std::size_t n = rec.q.size();
  const auto trim = static_cast<std::size_t>(std::ceil(filter.edge_trim_s / rec.sample_period_s));
  MotionSamples out;
  out.velocity_lag_samples = options.align_velocity_lag ? estimate_velocity_lag_samples(rec) : 0;
  const int lag = out.velocity_lag_samples;
  if (n < 2 * trim + 3 || trim < static_cast<std::size_t>(std::abs(lag))) {
    std::ostringstream what;
    what << rec.path << ": " << n << " samples leave none after trimming " << filter.edge_trim_s
         << " s (" << trim << " samples) at each end";
    throw RecordingError(what.str());
  }
  std::vector<JointVector> qdot, qddot;
  estimate_motion(rec, filter, qdot, qddot);
  for (std::size_t k = trim; k < n - trim; ++k) {
    out.q.push_back(rec.q[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(k) - lag)]);
    out.qdot.push_back(qdot[k]);
    out.qddot.push_back(qddot[k]);
    out.torque.push_back(rec.torque[k]);
  }
  return out;
}

std::vector<JointFit> score_model(const ArmModel& model, const std::vector<MotionSamples>& samples) {
  const std::size_t dof = model.dof();
  std::vector<std::vector<double>> predicted(dof), recorded(dof);
  for (const MotionSamples& m : samples) {
    for (std::size_t k = 0; k < m.q.size(); ++k) {
      const JointVector tau = model.inverse_dynamics_nm(m.q[k], m.qdot[k], m.qddot[k]);
      for (std::size_t j = 0; j < dof; ++j) {
        predicted[j].push_back(tau[j]);
        recorded[j].push_back(m.torque[k][j]);
      }
    }
  }
  std::vector<JointFit> fits;
  for (std::size_t j = 0; j < dof; ++j) fits.push_back(score_joint(predicted[j], recorded[j]));
  return fits;
}

std::vector<double> recorded_rms_nm(const std::vector<MotionSamples>& samples, std::size_t dof) {
  std::vector<double> sq(dof, 0.0);
  double count = 0.0;
  for (const MotionSamples& m : samples) {
    for (const JointVector& tau : m.torque)
      for (std::size_t j = 0; j < dof; ++j) sq[j] += tau[j] * tau[j];
    count += static_cast<double>(m.torque.size());
  }
  for (double& v : sq) v = std::sqrt(v / count);
  return sq;
}

std::vector<std::string> baxter_left_arm_joints() {
  return {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
}

ValidationReport validate_dynamics(const std::vector<DynamicsRecording>& recordings,
                                   const std::string& urdf_path, const AssistSpring& spring,
                                   const ValidationOptions& options) {
  if (recordings.empty()) throw RecordingError("validate_dynamics: no recordings given");
  check_compatible(recordings);

  ValidationReport report;
  report.sample_period_s = recordings.front().sample_period_s;
  report.joints = recordings.front().joints;
  report.assist_spring_enabled = spring.enabled;
  report.filter = options.filter;

  std::vector<std::string> urdf_joints;
  for (const std::string& j : report.joints) urdf_joints.push_back("left_" + j);
  const Chain chain = load_urdf_chain(urdf_path, kBaxterLeftArmBaseLink, urdf_joints);
  AssistSpring no_spring = spring;
  no_spring.enabled = false;

  std::vector<MotionSamples> samples;
  for (const DynamicsRecording& rec : recordings) {
    samples.push_back(prepare_motion(rec, options));
    report.samples += samples.back().q.size();
    report.files.push_back(rec.path);
    report.velocity_lag_samples.push_back(samples.back().velocity_lag_samples);
  }
  report.with_corrections = score_model(ArmModel(chain, spring), samples);
  report.without_corrections = score_model(ArmModel(chain, no_spring), samples);
  report.recorded_rms_nm = recorded_rms_nm(samples, report.joints.size());
  return report;
}

}  // namespace purkinje::sim
