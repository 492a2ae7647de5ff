// The cerebellar network of cerebellar_network.hpp, computed fast: the same model, the same
// layout and interface, the same spike trains (tests/cerebellar/test_fast_network.cpp).
//
// - Granule layer: one update per class of identical cells (granule_classes.hpp), bit for
//   bit the reference's.
// - PC and DCN: the reference's scheme in branch-free vector loops (vector_kernels.hpp);
//   potentials differ from the reference's by rounding only.
// - LTD: every depression in the step of its CF spike, one cell's arrivals at a time
//   (ltd_history.hpp); the weights are the reference's bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "purkinje/cerebellar/cerebellar_network.hpp"
#include "purkinje/cerebellar/granule_classes.hpp"
#include "purkinje/cerebellar/lif_neuron.hpp"
#include "purkinje/cerebellar/ltd_history.hpp"
#include "purkinje/cerebellar/network_params.hpp"
#include "purkinje/cerebellar/network_shape.hpp"
#include "purkinje/cerebellar/spike_delay_line.hpp"
#include "purkinje/cerebellar/vector_kernels.hpp"

namespace purkinje::cerebellar {

class FastCerebellarNetwork {
 public:
  // Off-RT: sizes every buffer; throws ParameterError on inconsistent parameters.
  // `kernels`: the vector loops (the widest this CPU runs unless a test asks for others).
  FastCerebellarNetwork(const NetworkShape& shape, const NetworkParams& params,
                        const VectorKernels& kernels = best_kernels());

  // RT: one control step, as CerebellarNetwork::step. Allocates nothing.
  void step(std::span<const std::uint32_t> mf_spikes, std::span<const std::uint32_t> cf_spikes) noexcept;
  // RT: back to rest, weights kept.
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
  std::span<const std::uint8_t> dcn_spikes() const noexcept { return dcn_spikes_; }
  std::span<const GcSpike> last_gc_spikes() const noexcept { return {gc_spikes_.data(), gc_spike_count_}; }
  std::uint64_t ltd_history_overflows() const noexcept { return ltd_.overflows(); }
  const LtdStats& ltd_stats() const noexcept { return ltd_.stats(); }
  // LTD synapse updates applied in the last step.
  std::uint64_t ltd_step_updates() const noexcept { return ltd_.step_updates(); }

  float gc_potential_mv(std::size_t gc) const noexcept { return granule_.potential_mv(static_cast<std::uint32_t>(gc)); }
  std::span<const double> pc_potentials_mv() const noexcept { return pc_v_mv_; }
  std::span<const double> dcn_potentials_mv() const noexcept { return dcn_v_mv_; }
  std::size_t granule_class_count() const noexcept { return granule_.class_count(); }
  std::uint64_t granule_rekeyed_cells() const noexcept { return granule_.rekeyed_cells(); }
  const GranuleClasses& granule() const noexcept { return granule_; }

 private:
  void deliver(std::int64_t s) noexcept;
  void integrate_purkinje(std::int64_t s) noexcept;
  void integrate_dcn() noexcept;

  NetworkShape shape_;
  NetworkParams params_;
  VectorKernels kernels_;
  std::size_t substeps_per_step_ = 4;
  std::int64_t delay_substeps_ = 2;
  std::int64_t substep_ = 0;
  LifStepper purkinje_, dcn_;
  GranuleClasses granule_;
  double dcn_mf_ampa_ns_ = 0.0;

  // Refractory substeps held as doubles (whole numbers): one type in the vector loops.
  std::vector<double> pc_v_mv_, pc_ampa_ns_, pc_refractory_;
  std::vector<double> dcn_v_mv_, dcn_ampa_ns_, dcn_nmda_ns_, dcn_gaba_ns_, dcn_refractory_;
  std::vector<double> scratch_;
  std::vector<std::uint32_t> pc_fired_;

  std::vector<float> weights_;
  SpikeDelayLine mf_line_, cf_line_, pf_line_, pc_line_;
  LtdHistory ltd_;

  LayerSpikes last_, total_;
  std::vector<std::uint8_t> dcn_spikes_;
  std::vector<GcSpike> gc_spikes_;
  std::size_t gc_spike_count_ = 0;
};

}  // namespace purkinje::cerebellar
