#include "purkinje/cerebellar/ltd_history.hpp"

#include <algorithm>
#include <utility>

namespace purkinje::cerebellar {
namespace {

// The same for PCs that spiked more than once in the substep: the reference applies each
// arrival's update once per repetition.
void depress_repeated(float* row, const std::uint32_t* pcs, const std::uint32_t* repeats, std::size_t n,
                      const float* dws, std::size_t n_dws, float w_min) noexcept {
  for (std::size_t k = 0; k < n; ++k) {
    float w = row[pcs[k]];
    for (std::size_t a = 0; a < n_dws; ++a)
      for (std::uint32_t r = 0; r < repeats[k]; ++r) w = std::max(w + dws[a], w_min);
    row[pcs[k]] = w;
  }
}

// The scratch the kernels gather rows' synapses into (see depress_rows).
constexpr std::size_t kGatheredSynapses = 512, kLanes = 16;

}  // namespace

LtdHistory::LtdHistory(std::size_t capacity, std::vector<double> kernel, std::size_t min_lag, std::size_t gcs,
                       std::size_t pcs, float w_min, const VectorKernels& kernels)
    : kernels_(kernels), ring_(capacity, Arrival{0, 0, 0, -1, kNever}), last_(gcs, -1), min_lag_(min_lag),
      max_lag_(kernel.size() - 1), pcs_(pcs), w_min_(w_min), spike_pcs_(pcs, 0), repeats_(pcs, 0),
      cells_(capacity), dws_(capacity, 0.0f),
      synapses_(std::max(kGatheredSynapses, (pcs + kLanes - 1) / kLanes * kLanes), 0.0f) {
  kernel_f_.reserve(kernel.size());
  for (double k : kernel) kernel_f_.push_back(static_cast<float>(k));
}

void LtdHistory::record(std::uint32_t gc, std::int64_t s) noexcept {
  const auto capacity = static_cast<std::int64_t>(ring_.size());
  const auto at = static_cast<std::uint32_t>(recorded_ % capacity);
  Arrival& slot = ring_[at];
  // The reference's count: an arrival overwritten while still inside the kernel's window.
  if (recorded_ - valid_from_ >= capacity && static_cast<std::size_t>(s - slot.substep) <= max_lag_) ++overflows_;
  const std::int64_t previous = last_[gc];
  const auto previous_slot = static_cast<std::uint32_t>(previous >= 0 ? previous % capacity : 0);
  // Still in the ring (not the slot this arrival takes): it learns when its cell came next.
  if (previous > recorded_ - capacity && previous >= valid_from_) ring_[previous_slot].next_substep = s;
  slot = {gc, previous_slot, s, previous, kNever};
  last_[gc] = recorded_++;
}

void LtdHistory::clear() noexcept { valid_from_ = recorded_; }

std::size_t LtdHistory::sort_pcs(std::span<const std::uint32_t> pcs) noexcept {
  // At most one slot per PC arrives per substep (the CF delay line's), so pcs fits.
  std::uint32_t* const out = spike_pcs_.data();
  std::copy(pcs.begin(), pcs.end(), out);
  if (!std::is_sorted(out, out + pcs.size())) std::sort(out, out + pcs.size());
  std::size_t n = 0;
  max_repeats_ = 1;
  for (std::size_t k = 0; k < pcs.size(); ++k) {
    if (n != 0 && out[n - 1] == out[k]) {
      max_repeats_ = std::max(max_repeats_, ++repeats_[n - 1]);
      continue;
    }
    out[n] = out[k];
    repeats_[n++] = 1;
  }
  return n;
}

void LtdHistory::depress(std::int64_t s, std::span<const std::uint32_t> pcs, float* weights) noexcept {
  if (pcs.empty()) return;
  const std::size_t n = sort_pcs(pcs), n_cells = collect_arrivals(s);
  if (max_repeats_ > 1) {
    for (std::size_t c = 0; c < n_cells; ++c)
      depress_repeated(weights + static_cast<std::size_t>(cells_[c].gc) * pcs_, spike_pcs_.data(), repeats_.data(), n,
                       dws_.data() + cells_[c].first_dw, cells_[c].n_dws, w_min_);
  } else {
    kernels_.depress_rows(weights, pcs_, cells_.data(), n_cells, spike_pcs_.data(), n, dws_.data(), w_min_,
                          synapses_.data(), synapses_.size());
  }
  std::uint64_t arrivals = 0;
  for (std::size_t c = 0; c < n_cells; ++c) arrivals += cells_[c].n_dws;
  const std::uint64_t updates = arrivals * pcs.size();
  step_updates_ += updates;
  stats_.updates += updates;
}

// The cells with arrivals in the window at substep s, each with the kernel values of its
// arrivals, newest first (the reference's order per synapse).
std::size_t LtdHistory::collect_arrivals(std::int64_t s) noexcept {
  const auto capacity = static_cast<std::int64_t>(ring_.size());
  const std::int64_t oldest = std::max(valid_from_, recorded_ - capacity);
  const Arrival* const ring = ring_.data();
  const float* const kernel = kernel_f_.data();
  float* const dws = dws_.data();
  const std::size_t max_lag = max_lag_, min_lag = min_lag_, last_slot = ring_.size() - 1;
  std::size_t n_cells = 0, n_dws = 0;
  std::size_t slot = recorded_ > 0 ? static_cast<std::size_t>((recorded_ - 1) % capacity) : 0;
  for (std::int64_t a = recorded_ - 1; a >= oldest; --a, slot = slot == 0 ? last_slot : slot - 1) {
    const Arrival& newest = ring[slot];
    const auto lag = static_cast<std::size_t>(s - newest.substep);
    if (lag > max_lag) break;
    // The cell's newest arrival in the window (its next one, if any, is too recent): its
    // older ones follow by their links.
    if (lag < min_lag || newest.next_substep <= s - static_cast<std::int64_t>(min_lag)) continue;
    LtdRow& cell = cells_[n_cells++];
    cell = {newest.gc, static_cast<std::uint32_t>(n_dws), 0};
    for (const Arrival* pf = &newest;;) {
      dws[n_dws++] = kernel[static_cast<std::size_t>(s - pf->substep)];
      if (pf->previous < oldest) break;
      pf = &ring[pf->previous_slot];
      if (static_cast<std::size_t>(s - pf->substep) > max_lag) break;
    }
    cell.n_dws = static_cast<std::uint32_t>(n_dws - cell.first_dw);
  }
  return n_cells;
}

}  // namespace purkinje::cerebellar
