// A task's desired end-effector path, from its first trajectory segment through the arm's
// kinematics: the centre, the point, joints and velocity at a trial time, the horizontal unit
// vector from the centre, the fastest point. Where the unstructured perturbations and the
// compliance probes sit comes from it. Off-RT, at plan time.
#pragma once

#include <array>
#include <cstddef>

#include "config/task_config.hpp"
#include "purkinje/types/joint_types.hpp"
#include "trial/forward_kinematics.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {

class TaskPath {
 public:
  // Throws NoSimulatorError without the simulator's kinematics, ConfigError on a bad trajectory.
  explicit TaskPath(const TaskConfig& task);

  const std::array<double, 3>& centre() const { return centre_; }
  std::size_t sample_at(double t_s) const;
  const JointVector& joints_at(double t_s) const { return trajectory_.sample(0, sample_at(t_s)).position_rad; }
  std::array<double, 3> at(double t_s) const { return fk_(joints_at(t_s)); }
  // Central difference of the path over one sample each side (the path repeats, trial after trial).
  std::array<double, 3> velocity_m_s(double t_s) const;
  // The time of the fastest sample in [from_s, to_s) of the trial.
  double fastest_time_s(double from_s, double to_s) const;
  std::array<double, 3> outward(double t_s, double length = 1.0) const;

 private:
  const TaskConfig& task_;
  Trajectory trajectory_;
  ForwardKinematics fk_;
  std::array<double, 3> centre_{0.0, 0.0, 0.0};
};

}  // namespace purkinje::app
