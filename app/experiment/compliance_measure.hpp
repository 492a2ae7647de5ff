// What `experiment compliance` measured, computed from the stages' own files: per controller the
// stiffness at each tracked and held point (telemetry.csv through the arm's kinematics), the
// dynamic stiffness, the MAE on the circle and the eight (trials.csv), the contact forces and the
// guide's work (forces.csv); and the frontier's two numbers. Off-RT.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "experiment/compliance_plan.hpp"
#include "experiment/stiffness.hpp"
#include "experiment/stage_csv.hpp"
#include "trial/forward_kinematics.hpp"

namespace purkinje::app {

struct PointStiffness {
  StiffnessEstimate cartesian;      // N/m
  std::vector<double> joint_nm_per_rad;  // s0..w2
};

struct ControllerMeasures {
  std::vector<PointStiffness> track, hold;  // per point; a point without data: not valid
  std::array<std::array<double, 3>, kDynamicHz.size()> dynamic_n_per_m{};  // [frequency][axis]
  // The static stiffness: the geometric mean over the tracked points of det(K)^(1/3) (the
  // eigenvalues' geometric mean); NaN when a point is missing or not positive definite.
  double static_stiffness_n_per_m = 0.0;
  // The frontier's stiffness: the 1 Hz dynamic stiffness, geometric mean over x, y, z (defined
  // for every controller: a magnitude, where a soft PID's static K is not settled in 0.5 s).
  double frontier_stiffness_n_per_m = 0.0;
  MeanSd circle_mae, circle_mae_aligned, eight_mae, eight_mae_aligned;  // rad, final 20 % of trials
  double obstacle_peak_n = 0.0, obstacle_quasi_static_n = 0.0;  // NaN: no contact
  double block_peak_n = 0.0, block_quasi_static_n = 0.0;
  // Whether the contact began at the wall's first sample: the arm was already past its plane when
  // it appeared (a wall appearing inside the arm, not an impact).
  bool obstacle_inside = false, block_inside = false;
  double guide_peak_n = 0.0, guide_person_work_j = 0.0, guide_arm_work_j = 0.0;
};

// Throws ResourceError naming a telemetry file that lacks its columns; a missing stage file gives NaN.
ControllerMeasures measure_controller(const CompliancePlan& plan, const ComplianceController& controller,
                                      const std::string& out_dir, const ForwardKinematics& fk);

// On the PID's (stiffness, MAE) curve, log-log interpolated: the stiffness where its MAE equals
// `mae`, and its MAE at `stiffness`; NaN outside the curve's range.
struct FrontierNumbers {
  double stiffness_for_mae = 0.0;
  double mae_at_stiffness = 0.0;
};
FrontierNumbers frontier_numbers(std::vector<std::array<double, 2>> pid_stiffness_mae, double mae, double stiffness);

}  // namespace purkinje::app
