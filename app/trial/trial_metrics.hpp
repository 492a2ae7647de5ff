// Per-trial tracking metrics as the paper defines them (eqs. 3-4): the mean over a trial's
// samples of |q_desired - q_actual| per joint, then the mean over the joints s0..w1.
// Two alignments: same instant (the paper's position-control MAE) and the actual position
// against the desired one `delay` samples earlier (its cerebellar MAE: the efferent delay).
// add() is RT-safe: all memory is sized in the constructor.
#pragma once

#include <cstddef>
#include <vector>

#include "purkinje/types/joint_types.hpp"
#include "purkinje/types/percentile.hpp"

namespace purkinje::app {

struct TrialResult {
  std::size_t samples = 0;
  double mae_rad = 0.0;
  double mae_aligned_rad = 0.0;
  JointVector mae_joint_rad{};  // same instant, per joint
  double max_abs_err_rad = 0.0;
  double torque_rms_nm = 0.0;   // over the trial's samples and the MAE joints
  double tick_p99_us = 0.0;     // compute time of read+update+write
  std::size_t stale_samples = 0;  // held without fresh state, left out of the scores
};

class TrialMetrics {
 public:
  TrialMetrics(std::size_t joints, std::size_t delay_samples, std::size_t samples_per_trial);

  // Off-RT, between trials. The desired-position history carries over, so the aligned
  // MAE of trial n > 0 compares its first samples with the end of trial n - 1.
  void begin_trial() noexcept;
  void add(const JointVector& desired_rad, const JointVector& actual_rad, const JointVector& torque_nm,
           double compute_us) noexcept;
  // A tick the loop held without fresh state: its desired position keeps the delay line in
  // step, but the stale actual position is not scored.
  void add_stale(const JointVector& desired_rad) noexcept;
  // Off-RT.
  TrialResult result() const;

  std::size_t joints() const noexcept { return joints_; }
  std::size_t delay_samples() const noexcept { return delay_; }

 private:
  std::size_t joints_;
  std::size_t delay_;
  std::vector<JointVector> history_;  // ring of the last delay + 1 desired positions
  std::size_t history_count_ = 0;     // samples pushed since construction
  std::size_t samples_ = 0;
  std::size_t aligned_samples_ = 0;
  std::size_t stale_samples_ = 0;
  JointVector abs_err_sum_{};
  JointVector aligned_abs_err_sum_{};
  double max_abs_err_ = 0.0;
  double torque_sq_sum_ = 0.0;
  std::vector<double> compute_us_;
};

}  // namespace purkinje::app
