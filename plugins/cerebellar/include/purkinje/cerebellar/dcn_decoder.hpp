// DCN spikes to torque (eqs. 5-7): per joint, agonist minus antagonist spikes of the step,
// averaged over the last `window` steps, times nm_per_spike[j].
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "purkinje/cerebellar/network_shape.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::cerebellar {

class DcnDecoder {
 public:
  DcnDecoder() = default;
  DcnDecoder(const NetworkShape& shape, std::vector<double> nm_per_spike, std::size_t window_steps)
      : shape_(shape), nm_per_spike_(std::move(nm_per_spike)), window_(window_steps),
        history_(shape.joints * window_steps, 0), sum_(shape.joints, 0) {
    if (nm_per_spike_.size() != shape.joints)
      throw ParameterError("dcn decoder: expected one torque per spike per joint");
    if (window_steps == 0) throw ParameterError("dcn decoder: window: expected >= 1 step");
  }

  // RT: feeds one step's spikes per DCN; writes the torque of each joint.
  void update(std::span<const std::uint8_t> dcn_spikes, std::span<double> torque_nm) noexcept {
    const std::size_t s = shape_.cells_per_side;
    for (std::size_t j = 0; j < shape_.joints; ++j) {
      long net = 0;
      for (std::size_t i = 0; i < s; ++i) net += dcn_spikes[j * 2 * s + i] - dcn_spikes[j * 2 * s + s + i];
      long& slot = history_[j * window_ + head_];
      sum_[j] += net - slot;
      slot = net;
      torque_nm[j] = nm_per_spike_[j] * static_cast<double>(sum_[j]) / static_cast<double>(window_);
    }
    head_ = (head_ + 1) % window_;
  }

  void reset() noexcept {
    for (auto& x : history_) x = 0;
    for (auto& x : sum_) x = 0;
    head_ = 0;
  }

 private:
  NetworkShape shape_;
  std::vector<double> nm_per_spike_;
  std::size_t window_ = 15;
  std::size_t head_ = 0;
  std::vector<long> history_;
  std::vector<long> sum_;
};

}  // namespace purkinje::cerebellar
