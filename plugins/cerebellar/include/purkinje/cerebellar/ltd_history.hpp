// The PF arrivals remembered for LTD, and the depressions a CF spike makes with them.
//
// A CF spike on PC i at substep s depresses w[gc][i] by beta k(lag) for every PF arrival of
// gc inside the kernel's window (eq. 16), applied in the step of the spike: nothing waits.
// The reference walks the arrivals newest first and, per arrival, updates every PC of the
// spike. Here each arrival also links to the previous one of the same cell, so one cell's
// arrivals in the window are walked together: its row's synapses of the spiking PCs are
// loaded once, take every update of that cell in the reference's order (one vector
// operation for all PCs per arrival) and are stored once. Per synapse the sequence of float
// operations is the reference's, so the weights are its own bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "purkinje/cerebellar/vector_kernels.hpp"

namespace purkinje::cerebellar {

struct LtdStats {
  // Synapse updates applied (one PF arrival x one CF spike), all in the step of their CF spike.
  std::uint64_t updates = 0;
};

class LtdHistory {
 public:
  LtdHistory() = default;
  // Off-RT. `kernel`: beta k(-lag dt) by lag in substeps, lags [min_lag, kernel.size() - 1].
  LtdHistory(std::size_t capacity, std::vector<double> kernel, std::size_t min_lag, std::size_t gcs, std::size_t pcs,
             float w_min, const VectorKernels& kernels = best_kernels());

  // RT: a PF of cell `gc` arrived at substep `s`.
  void record(std::uint32_t gc, std::int64_t s) noexcept;
  // RT: the CFs of `pcs` arrived at substep `s`: depresses `weights` (w[gc * pcs + i]).
  void depress(std::int64_t s, std::span<const std::uint32_t> pcs, float* weights) noexcept;
  // RT: a new control step (step_updates() counts from here).
  void begin_step() noexcept { step_updates_ = 0; }
  // RT: forgets every arrival.
  void clear() noexcept;

  std::uint64_t overflows() const noexcept { return overflows_; }
  const LtdStats& stats() const noexcept { return stats_; }
  std::uint64_t step_updates() const noexcept { return step_updates_; }

 private:
  struct Arrival {
    std::uint32_t gc;
    std::uint32_t previous_slot;  // where the cell's previous arrival sits in the ring
    std::int64_t substep;
    std::int64_t previous;      // absolute index of the cell's previous arrival, -1: none
    std::int64_t next_substep;  // when the cell's next arrival came, kNever: not yet
  };
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  // The spike's PCs ascending, each once, with how often it spiked (the reference applies a
  // repeated PC's update once per repetition); the number of distinct PCs.
  std::size_t sort_pcs(std::span<const std::uint32_t> pcs) noexcept;
  std::size_t collect_arrivals(std::int64_t s) noexcept;

  VectorKernels kernels_;
  std::vector<Arrival> ring_;
  std::int64_t recorded_ = 0;  // arrivals ever recorded; arrival a sits at a % capacity
  std::int64_t valid_from_ = 0;  // the first arrival since clear()
  std::vector<std::int64_t> last_;  // per GC: absolute index of its newest arrival, -1: none
  std::vector<float> kernel_f_;  // beta k as the float the weights add
  std::size_t min_lag_ = 0, max_lag_ = 0, pcs_ = 0;
  float w_min_ = 0.0f;
  std::vector<std::uint32_t> spike_pcs_, repeats_;
  std::uint32_t max_repeats_ = 1;
  std::vector<LtdRow> cells_;  // the cells with arrivals in a spike's window (one per arrival at most)
  std::vector<float> dws_;   // their arrivals' updates (one per arrival in the ring at most)
  std::vector<float> synapses_;  // rows' synapses of the spiking PCs, gathered
  std::uint64_t overflows_ = 0, step_updates_ = 0;
  LtdStats stats_;
};

}  // namespace purkinje::cerebellar
