#include "purkinje/cerebellar/fast_network.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "purkinje/cerebellar/network_checks.hpp"
#include "purkinje/cerebellar/stdp_kernel.hpp"

namespace purkinje::cerebellar {
namespace {

LtdHistory make_ltd(const NetworkShape& shape, const NetworkParams& params, const VectorKernels& kernels) {
  const auto& pl = params.plasticity;
  const double dt = params.substep_ms;
  const auto max_lag = static_cast<std::size_t>(std::floor(pl.ltd_window_ms / dt));
  const auto min_lag = static_cast<std::size_t>(std::floor(pl.ltd_dk_ms / dt)) + 1;
  std::vector<double> kernel(max_lag + 1, 0.0);
  for (std::size_t lag = 0; lag <= max_lag; ++lag)
    kernel[lag] = pl.ltd_ns * ltd_kernel(-static_cast<double>(lag) * dt, pl.ltd_tau_ms, pl.ltd_dk_ms);
  return LtdHistory(pl.ltd_history_capacity, std::move(kernel), min_lag, shape.gc_count(), shape.pc_count(),
                    static_cast<float>(params.weights.pf_pc_min_ns), kernels);
}

}  // namespace

FastCerebellarNetwork::FastCerebellarNetwork(const NetworkShape& shape, const NetworkParams& params,
                                             const VectorKernels& kernels)
    : shape_(shape), params_(params), kernels_(kernels) {
  const NetworkTiming timing = check_network(shape, params);
  substeps_per_step_ = timing.substeps_per_step;
  delay_substeps_ = timing.delay_substeps;
  const double dt = params.substep_ms;
  purkinje_ = LifStepper(params.purkinje, dt);
  dcn_ = LifStepper(params.dcn, dt);
  granule_ = GranuleClasses(shape, LifStepper(params.granule, dt), params.weights.mf_gc_ns, kernels);

  const std::size_t n_mf = shape.mf_count(), n_gc = shape.gc_count(), n_pc = shape.pc_count();
  pc_v_mv_.assign(n_pc, params.purkinje.el_mv);
  pc_ampa_ns_.assign(n_pc, 0.0);
  pc_refractory_.assign(n_pc, 0);
  dcn_v_mv_.assign(n_pc, params.dcn.el_mv);
  dcn_ampa_ns_.assign(n_pc, 0.0);
  dcn_nmda_ns_.assign(n_pc, 0.0);
  dcn_gaba_ns_.assign(n_pc, 0.0);
  dcn_refractory_.assign(n_pc, 0);
  scratch_.assign(n_pc, 0.0);
  pc_fired_.assign(n_pc, 0);
  weights_.assign(n_gc * n_pc, static_cast<float>(params.weights.pf_pc_init_ns));

  const auto delay = static_cast<std::size_t>(delay_substeps_);
  mf_line_ = SpikeDelayLine(delay, n_mf);
  cf_line_ = SpikeDelayLine(delay, n_pc);
  pf_line_ = SpikeDelayLine(delay, n_gc);
  pc_line_ = SpikeDelayLine(delay, n_pc);
  ltd_ = make_ltd(shape, params, kernels);

  dcn_spikes_.assign(n_pc, 0);
  gc_spikes_.assign(n_gc * substeps_per_step_, GcSpike{0, 0});
}

void FastCerebellarNetwork::reset_activity() noexcept {
  ltd_.clear();
  granule_.reset();
  std::fill(pc_v_mv_.begin(), pc_v_mv_.end(), params_.purkinje.el_mv);
  std::fill(pc_ampa_ns_.begin(), pc_ampa_ns_.end(), 0.0);
  std::fill(pc_refractory_.begin(), pc_refractory_.end(), 0);
  std::fill(dcn_v_mv_.begin(), dcn_v_mv_.end(), params_.dcn.el_mv);
  std::fill(dcn_ampa_ns_.begin(), dcn_ampa_ns_.end(), 0.0);
  std::fill(dcn_nmda_ns_.begin(), dcn_nmda_ns_.end(), 0.0);
  std::fill(dcn_gaba_ns_.begin(), dcn_gaba_ns_.end(), 0.0);
  std::fill(dcn_refractory_.begin(), dcn_refractory_.end(), 0);
  dcn_mf_ampa_ns_ = 0.0;
  mf_line_.clear_all();
  cf_line_.clear_all();
  pf_line_.clear_all();
  pc_line_.clear_all();
}

void FastCerebellarNetwork::step(std::span<const std::uint32_t> mf_spikes,
                                 std::span<const std::uint32_t> cf_spikes) noexcept {
  last_ = {};
  gc_spike_count_ = 0;
  std::fill(dcn_spikes_.begin(), dcn_spikes_.end(), std::uint8_t{0});
  ltd_.begin_step();
  const std::int64_t s0 = substep_;
  for (std::uint32_t m : mf_spikes)
    if (m < shape_.mf_count()) {
      mf_line_.push(s0 + delay_substeps_, m);
      ++last_.mf;
    }
  for (std::uint32_t c : cf_spikes)
    if (c < shape_.pc_count()) {
      cf_line_.push(s0 + delay_substeps_, c);
      ++last_.cf;
    }
  for (std::size_t k = 0; k < substeps_per_step_; ++k) {
    const std::int64_t s = s0 + static_cast<std::int64_t>(k);
    deliver(s);
    const std::int64_t due = s + 1 + delay_substeps_;
    for (std::uint32_t gc : granule_.advance()) {
      pf_line_.push(due, gc);
      if (gc_spike_count_ < gc_spikes_.size()) gc_spikes_[gc_spike_count_++] = {gc, s};
      ++last_.gc;
    }
    integrate_purkinje(s);
    integrate_dcn();
  }
  substep_ = s0 + static_cast<std::int64_t>(substeps_per_step_);
  total_.mf += last_.mf;
  total_.gc += last_.gc;
  total_.cf += last_.cf;
  total_.pc += last_.pc;
  total_.dcn += last_.dcn;
}

// As CerebellarNetwork::deliver.
void FastCerebellarNetwork::deliver(std::int64_t s) noexcept {
  const auto& w = params_.weights;
  const auto& pl = params_.plasticity;
  for (std::uint32_t m : mf_line_.due(s)) {
    granule_.receive(m);
    dcn_mf_ampa_ns_ += w.mf_dcn_ns;
  }
  mf_line_.clear(s);

  const auto cfs = cf_line_.due(s);
  for (std::uint32_t i : cfs) {
    pc_ampa_ns_[i] += w.cf_pc_ns;
    dcn_ampa_ns_[i] += w.cf_dcn_ampa_ns;
    dcn_nmda_ns_[i] += w.cf_dcn_nmda_ns;
  }

  const std::size_t n_pc = shape_.pc_count();
  const auto ltp = static_cast<float>(pl.ltp_ns);
  const auto w_max = static_cast<float>(w.pf_pc_max_ns);
  double* const g = pc_ampa_ns_.data();
  for (std::uint32_t gc : pf_line_.due(s)) {
    kernels_.transmit_parallel_fibre(n_pc, weights_.data() + static_cast<std::size_t>(gc) * n_pc, g, ltp, w_max,
                                     pl.learning);
    ltd_.record(gc, s);
  }
  pf_line_.clear(s);

  if (pl.learning && !cfs.empty()) ltd_.depress(s, cfs, weights_.data());
  cf_line_.clear(s);

  for (std::uint32_t i : pc_line_.due(s)) dcn_gaba_ns_[i] += w.pc_dcn_ns;
  pc_line_.clear(s);
}

void FastCerebellarNetwork::integrate_purkinje(std::int64_t s) noexcept {
  const std::size_t n_fired = kernels_.advance_purkinje_cells(purkinje_, pc_v_mv_.size(), pc_v_mv_.data(),
                                                              pc_ampa_ns_.data(), pc_refractory_.data(),
                                                              pc_fired_.data(), scratch_.data());
  const std::int64_t due = s + 1 + delay_substeps_;
  for (std::size_t k = 0; k < n_fired; ++k) pc_line_.push(due, pc_fired_[k]);
  last_.pc += n_fired;
}

void FastCerebellarNetwork::integrate_dcn() noexcept {
  const double mf_mean = dcn_mf_ampa_ns_ * dcn_.ampa.mean;
  dcn_mf_ampa_ns_ *= dcn_.ampa.decay;
  last_.dcn += kernels_.advance_dcn_cells(dcn_, mf_mean, dcn_v_mv_.size(), dcn_v_mv_.data(), dcn_ampa_ns_.data(),
                                          dcn_nmda_ns_.data(), dcn_gaba_ns_.data(), dcn_refractory_.data(),
                                          dcn_spikes_.data(), scratch_.data());
}

}  // namespace purkinje::cerebellar
