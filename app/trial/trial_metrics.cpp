#include "trial/trial_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace purkinje::app {

TrialMetrics::TrialMetrics(std::size_t joints, std::size_t delay_samples, std::size_t samples_per_trial)
    : joints_(std::min(joints, kMaxJoints)), delay_(delay_samples), history_(delay_samples + 1) {
  compute_us_.reserve(samples_per_trial);
}

void TrialMetrics::begin_trial() noexcept {
  samples_ = 0;
  aligned_samples_ = 0;
  stale_samples_ = 0;
  abs_err_sum_.fill(0.0);
  aligned_abs_err_sum_.fill(0.0);
  max_abs_err_ = 0.0;
  torque_sq_sum_ = 0.0;
  compute_us_.clear();
}

void TrialMetrics::add(const JointVector& desired_rad, const JointVector& actual_rad, const JointVector& torque_nm,
                       double compute_us) noexcept {
  history_[history_count_ % history_.size()] = desired_rad;
  ++history_count_;
  const bool aligned = history_count_ > delay_;
  const JointVector& earlier = history_[(history_count_ - 1 - (aligned ? delay_ : 0)) % history_.size()];
  for (std::size_t j = 0; j < joints_; ++j) {
    const double err = std::abs(desired_rad[j] - actual_rad[j]);
    abs_err_sum_[j] += err;
    max_abs_err_ = std::max(max_abs_err_, err);
    if (aligned) aligned_abs_err_sum_[j] += std::abs(earlier[j] - actual_rad[j]);
    torque_sq_sum_ += torque_nm[j] * torque_nm[j];
  }
  ++samples_;
  if (aligned) ++aligned_samples_;
  if (compute_us_.size() < compute_us_.capacity()) compute_us_.push_back(compute_us);  // never reallocates
}

void TrialMetrics::add_stale(const JointVector& desired_rad) noexcept {
  history_[history_count_ % history_.size()] = desired_rad;
  ++history_count_;
  ++stale_samples_;
}

TrialResult TrialMetrics::result() const {
  TrialResult r;
  r.samples = samples_;
  r.stale_samples = stale_samples_;
  if (samples_ == 0 || joints_ == 0) return r;
  const double n = static_cast<double>(samples_);
  for (std::size_t j = 0; j < joints_; ++j) {
    r.mae_joint_rad[j] = abs_err_sum_[j] / n;
    r.mae_rad += r.mae_joint_rad[j];
    if (aligned_samples_ > 0) r.mae_aligned_rad += aligned_abs_err_sum_[j] / static_cast<double>(aligned_samples_);
  }
  r.mae_rad /= static_cast<double>(joints_);
  r.mae_aligned_rad /= static_cast<double>(joints_);
  r.max_abs_err_rad = max_abs_err_;
  r.torque_rms_nm = std::sqrt(torque_sq_sum_ / (n * static_cast<double>(joints_)));
  std::vector<double> ticks = compute_us_;
  r.tick_p99_us = percentile(ticks, 0.99);
  return r;
}

}  // namespace purkinje::app
