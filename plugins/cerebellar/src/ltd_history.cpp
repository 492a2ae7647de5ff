#include "purkinje/cerebellar/ltd_history.hpp"

#include <algorithm>
#include <utility>

namespace purkinje::cerebellar {

LtdHistory::LtdHistory(std::size_t capacity, std::vector<double> kernel, std::size_t min_lag, std::size_t pcs,
                       float w_min, std::size_t max_jobs)
    : ring_(capacity, Arrival{0, 0}), kernel_(std::move(kernel)), min_lag_(min_lag), max_lag_(kernel_.size() - 1),
      pcs_(pcs), w_min_(w_min), queue_(max_jobs), queue_pcs_(max_jobs * pcs, 0) {}

void LtdHistory::record(std::uint32_t gc, std::int64_t s) noexcept {
  const auto capacity = static_cast<std::int64_t>(ring_.size());
  Arrival& slot = ring_[static_cast<std::size_t>(recorded_ % capacity)];
  // The reference's count: an arrival overwritten while still inside the kernel's window.
  if (recorded_ >= capacity && static_cast<std::size_t>(s - slot.substep) <= max_lag_) ++overflows_;
  slot = {gc, s};
  ++recorded_;
}

void LtdHistory::request(std::int64_t s, std::span<const std::uint32_t> pcs, float* weights) noexcept {
  if (pcs.empty()) return;
  while (jobs_ == queue_.size()) {  // never drop: the oldest job runs past the budget
    ++stats_.overruns;
    run_front(weights, false);
  }
  const std::size_t slot = (front_ + jobs_) % queue_.size();
  queue_[slot] = {s, step_, pcs.size(), recorded_ - 1};
  std::copy(pcs.begin(), pcs.end(), queue_pcs_.begin() + static_cast<std::ptrdiff_t>(slot * pcs_));
  ++jobs_;
  stats_.pending_jobs = jobs_;
}

void LtdHistory::begin_step(std::uint64_t budget) noexcept {
  ++step_;
  budget_ = budget;
  used_ = 0;
}

void LtdHistory::drain(float* weights) noexcept {
  while (jobs_ != 0 && run_front(weights, true)) {
  }
}

void LtdHistory::finish_and_clear(float* weights) noexcept {
  while (jobs_ != 0) run_front(weights, false);
  recorded_ = 0;
}

bool LtdHistory::run_front(float* weights, bool bounded) noexcept {
  Job& job = queue_[front_];
  const std::uint32_t* pcs = queue_pcs_.data() + front_ * pcs_;
  const auto capacity = static_cast<std::int64_t>(ring_.size());
  while (job.next >= 0 && job.next >= recorded_ - capacity) {
    const Arrival& pf = ring_[static_cast<std::size_t>(job.next % capacity)];
    const auto lag = static_cast<std::size_t>(job.substep - pf.substep);
    if (lag > max_lag_) break;
    if (lag >= min_lag_) {
      if (bounded && budget_ != 0 && used_ != 0 && used_ + job.pc_count > budget_) return false;
      const auto dw = static_cast<float>(kernel_[lag]);
      float* const row = weights + static_cast<std::size_t>(pf.gc) * pcs_;
      for (std::size_t k = 0; k < job.pc_count; ++k) row[pcs[k]] = std::max(row[pcs[k]] + dw, w_min_);
      used_ += job.pc_count;
      stats_.updates += job.pc_count;
      if (job.step != step_) {
        stats_.deferred_updates += job.pc_count;
        stats_.max_delay_steps = std::max(stats_.max_delay_steps, step_ - job.step);
      }
    }
    --job.next;
  }
  // Arrivals overwritten while the job waited are lost to it: counted like the reference's.
  if (job.step != step_ && job.next >= 0 && job.next < recorded_ - capacity) ++overflows_;
  front_ = (front_ + 1) % queue_.size();
  --jobs_;
  stats_.pending_jobs = jobs_;
  return true;
}

}  // namespace purkinje::cerebellar
