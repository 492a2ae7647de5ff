// The desired trajectory as the loop sees it: trial n plays segment order[n], sample by
// sample. Everything is precomputed at construction; sample() only indexes.
#pragma once

#include <cstdint>
#include <vector>

#include "purkinje/loop/control_loop.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {

class TrialReference final : public ReferenceSource {
 public:
  TrialReference(const Trajectory& trajectory, std::vector<std::uint32_t> segment_of_trial)
      : trajectory_(trajectory), segment_of_trial_(std::move(segment_of_trial)) {}

  // Off-RT, between trials: the loop tick at which `trial` starts.
  void begin_trial(std::uint64_t trial, std::uint64_t first_tick) noexcept {
    segment_ = segment_of_trial_.empty() ? 0 : segment_of_trial_[trial < segment_of_trial_.size() ? trial : 0];
    first_tick_ = first_tick;
  }

  // Past the trial's end it holds the last sample.
  void sample(std::uint64_t tick, JointReference& out) noexcept override {
    const std::uint64_t last = trajectory_.samples_per_segment - 1;
    const std::uint64_t index = tick < first_tick_ ? 0 : (tick - first_tick_ < last ? tick - first_tick_ : last);
    out = trajectory_.sample(segment_, static_cast<std::size_t>(index));
  }

  std::uint32_t segment_of(std::uint64_t trial) const { return segment_of_trial_.at(trial); }

 private:
  const Trajectory& trajectory_;
  std::vector<std::uint32_t> segment_of_trial_;
  std::uint32_t segment_ = 0;
  std::uint64_t first_tick_ = 0;
};

}  // namespace purkinje::app
