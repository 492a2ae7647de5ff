// Spikes in flight along a connection with a fixed delay: one slot of cell indices per
// substep, sized at configure (a slot can hold every cell of the layer), never reallocated.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace purkinje::cerebellar {

class SpikeDelayLine {
 public:
  SpikeDelayLine() = default;
  // Spikes pushed for substep s + delay are read back at s; cells = the sending layer's size.
  SpikeDelayLine(std::size_t delay_substeps, std::size_t cells)
      : depth_(delay_substeps + 2), cells_(cells), index_(depth_ * cells), count_(depth_, 0) {}

  void push(std::int64_t due_substep, std::uint32_t cell) noexcept {
    const std::size_t slot = slot_of(due_substep);
    index_[slot * cells_ + count_[slot]++] = cell;
  }
  std::span<const std::uint32_t> due(std::int64_t substep) const noexcept {
    const std::size_t slot = slot_of(substep);
    return {index_.data() + slot * cells_, count_[slot]};
  }
  void clear(std::int64_t substep) noexcept { count_[slot_of(substep)] = 0; }
  void clear_all() noexcept {
    for (auto& c : count_) c = 0;
  }

 private:
  std::size_t slot_of(std::int64_t substep) const noexcept {
    return static_cast<std::size_t>(substep % static_cast<std::int64_t>(depth_));
  }
  std::size_t depth_ = 0;
  std::size_t cells_ = 0;
  std::vector<std::uint32_t> index_;
  std::vector<std::size_t> count_;
};

}  // namespace purkinje::cerebellar
