// The spiking cerebellum of Abadia et al.: MF -> GC -> (PF) -> PC -> DCN, with CFs teaching
// the PF-PC synapses. Input and output are spikes; encoders and decoders live beside it.
//
// Layout: GC g of joint j with fibres (a, b, c, d) of its four MF subgroups is
// g = j M^4 + ((a M + b) M + c) M + d (M = mf_per_variable); MF m of joint j, variable v,
// field k is m = j 4M + v M + k; PC/CF/DCN i of joint j is j 2S + i, agonists first (S =
// cells_per_side). PF-PC weights are float32, one contiguous row of all PCs per GC
// (w[g * pc_count + i]): 144 MB at the paper's size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "purkinje/cerebellar/lif_neuron.hpp"
#include "purkinje/cerebellar/network_params.hpp"
#include "purkinje/cerebellar/network_shape.hpp"
#include "purkinje/cerebellar/spike_delay_line.hpp"

namespace purkinje::cerebellar {

struct LayerSpikes {
  std::uint64_t mf = 0;
  std::uint64_t gc = 0;
  std::uint64_t cf = 0;
  std::uint64_t pc = 0;
  std::uint64_t dcn = 0;
};

struct GcSpike {
  std::uint32_t gc;
  std::int64_t substep;  // absolute substep at whose end the cell fired
};

class CerebellarNetwork {
 public:
  // Off-RT: sizes every buffer; throws ParameterError on inconsistent parameters.
  CerebellarNetwork(const NetworkShape& shape, const NetworkParams& params);

  // RT: one control step. `mf_spikes` and `cf_spikes` are the fibres firing at the step's
  // start (indices past the layer are ignored). Allocates nothing.
  void step(std::span<const std::uint32_t> mf_spikes, std::span<const std::uint32_t> cf_spikes) noexcept;

  // RT: back to the resting state (potentials, conductances, spikes in flight), weights kept.
  void reset_activity() noexcept;

  void set_learning(bool on) noexcept { params_.plasticity.learning = on; }
  bool learning() const noexcept { return params_.plasticity.learning; }

  const NetworkShape& shape() const noexcept { return shape_; }
  const NetworkParams& params() const noexcept { return params_; }
  std::size_t substeps_per_step() const noexcept { return substeps_per_step_; }
  std::int64_t substeps_done() const noexcept { return substep_; }

  std::span<float> weights() noexcept { return weights_; }
  std::span<const float> weights() const noexcept { return weights_; }
  float weight(std::size_t gc, std::size_t pc) const noexcept { return weights_[gc * shape_.pc_count() + pc]; }

  const LayerSpikes& last_step_spikes() const noexcept { return last_; }
  const LayerSpikes& total_spikes() const noexcept { return total_; }
  // Spikes of each DCN in the last step (for decoding and rasters).
  std::span<const std::uint8_t> dcn_spikes() const noexcept { return dcn_spikes_; }
  std::span<const GcSpike> last_gc_spikes() const noexcept { return {gc_spikes_.data(), gc_spike_count_}; }
  // PF spikes that fell out of the LTD history while still inside the kernel's window.
  std::uint64_t ltd_history_overflows() const noexcept { return ltd_overflows_; }
  // Membrane potentials, for comparing engines.
  float gc_potential_mv(std::size_t gc) const noexcept { return gc_v_mv_[gc]; }
  std::span<const double> pc_potentials_mv() const noexcept { return pc_v_mv_; }
  std::span<const double> dcn_potentials_mv() const noexcept { return dcn_v_mv_; }

 private:
  void deliver(std::int64_t s) noexcept;
  void depress(std::int64_t s, std::span<const std::uint32_t> pcs) noexcept;
  void integrate_granule(std::int64_t s) noexcept;
  void integrate_purkinje(std::int64_t s) noexcept;
  void integrate_dcn() noexcept;

  NetworkShape shape_;
  NetworkParams params_;
  std::size_t substeps_per_step_ = 4;
  std::int64_t delay_substeps_ = 2;
  std::int64_t substep_ = 0;
  LifStepper granule_, purkinje_, dcn_;

  // MF -> GC weights are all equal, so a GC's conductance is the sum of its four fibres'
  // traces: one trace per MF instead of one conductance per GC. Per substep, the sums and
  // membrane factors of the fibre pairs (a, b) and (c, d) are tabulated (M^2 each per joint).
  std::vector<double> mf_trace_ns_;
  std::vector<float> pair_ab_ns_, pair_ab_factor_, pair_cd_ns_, pair_cd_factor_;
  // GC state in float32: V resolves 4e-6 mV at -65 mV, far below what the model means.
  std::vector<float> gc_v_mv_;
  std::vector<std::int32_t> gc_refractory_;
  double dcn_mf_ampa_ns_ = 0.0;  // every MF reaches every DCN with one weight: one trace

  std::vector<double> pc_v_mv_, pc_ampa_ns_;
  std::vector<int> pc_refractory_;
  std::vector<double> dcn_v_mv_, dcn_ampa_ns_, dcn_nmda_ns_, dcn_gaba_ns_;
  std::vector<int> dcn_refractory_;

  std::vector<float> weights_;

  SpikeDelayLine mf_line_, cf_line_, pf_line_, pc_line_;

  // LTD history: PF arrivals, a ring in arrival order.
  struct PfArrival {
    std::uint32_t gc;
    std::int64_t substep;
  };
  std::vector<PfArrival> history_;
  std::size_t history_head_ = 0;  // next slot to write
  std::size_t history_size_ = 0;
  std::vector<double> ltd_kernel_;  // beta k(-lag dt) by lag in substeps
  std::size_t ltd_min_lag_ = 0, ltd_max_lag_ = 0;
  std::uint64_t ltd_overflows_ = 0;

  LayerSpikes last_, total_;
  std::vector<std::uint8_t> dcn_spikes_;
  std::vector<GcSpike> gc_spikes_;
  std::size_t gc_spike_count_ = 0;
};

}  // namespace purkinje::cerebellar
