#include "purkinje/cerebellar/cerebellar_network.hpp"

#include <algorithm>
#include <cmath>

#include "purkinje/cerebellar/network_checks.hpp"
#include "purkinje/cerebellar/stdp_kernel.hpp"

namespace purkinje::cerebellar {

CerebellarNetwork::CerebellarNetwork(const NetworkShape& shape, const NetworkParams& params)
    : shape_(shape), params_(params) {
  const NetworkTiming timing = check_network(shape, params);
  substeps_per_step_ = timing.substeps_per_step;
  delay_substeps_ = timing.delay_substeps;
  const double dt = params.substep_ms;
  const auto& w = params.weights;
  const auto& pl = params.plasticity;

  granule_ = LifStepper(params.granule, dt);
  purkinje_ = LifStepper(params.purkinje, dt);
  dcn_ = LifStepper(params.dcn, dt);

  const std::size_t n_mf = shape.mf_count(), n_gc = shape.gc_count(), n_pc = shape.pc_count();
  mf_trace_ns_.assign(n_mf, 0.0);
  const std::size_t pairs = shape.joints * shape.mf_per_variable * shape.mf_per_variable;
  pair_ab_ns_.assign(pairs, 0.0f);
  pair_ab_factor_.assign(pairs, 1.0f);
  pair_cd_ns_.assign(pairs, 0.0f);
  pair_cd_factor_.assign(pairs, 1.0f);
  gc_v_mv_.assign(n_gc, static_cast<float>(params.granule.el_mv));
  gc_refractory_.assign(n_gc, 0);
  pc_v_mv_.assign(n_pc, params.purkinje.el_mv);
  pc_ampa_ns_.assign(n_pc, 0.0);
  pc_refractory_.assign(n_pc, 0);
  dcn_v_mv_.assign(n_pc, params.dcn.el_mv);
  dcn_ampa_ns_.assign(n_pc, 0.0);
  dcn_nmda_ns_.assign(n_pc, 0.0);
  dcn_gaba_ns_.assign(n_pc, 0.0);
  dcn_refractory_.assign(n_pc, 0);
  weights_.assign(n_gc * n_pc, static_cast<float>(w.pf_pc_init_ns));

  const auto delay = static_cast<std::size_t>(delay_substeps_);
  mf_line_ = SpikeDelayLine(delay, n_mf);
  cf_line_ = SpikeDelayLine(delay, n_pc);
  pf_line_ = SpikeDelayLine(delay, n_gc);
  pc_line_ = SpikeDelayLine(delay, n_pc);

  history_.assign(pl.ltd_history_capacity, PfArrival{0, 0});
  ltd_max_lag_ = static_cast<std::size_t>(std::floor(pl.ltd_window_ms / dt));
  ltd_min_lag_ = static_cast<std::size_t>(std::floor(pl.ltd_dk_ms / dt)) + 1;
  ltd_kernel_.assign(ltd_max_lag_ + 1, 0.0);
  for (std::size_t lag = 0; lag <= ltd_max_lag_; ++lag)
    ltd_kernel_[lag] = pl.ltd_ns * ltd_kernel(-static_cast<double>(lag) * dt, pl.ltd_tau_ms, pl.ltd_dk_ms);

  dcn_spikes_.assign(n_pc, 0);
  gc_spikes_.assign(n_gc * substeps_per_step_, GcSpike{0, 0});
}

void CerebellarNetwork::reset_activity() noexcept {
  std::fill(mf_trace_ns_.begin(), mf_trace_ns_.end(), 0.0);
  std::fill(gc_v_mv_.begin(), gc_v_mv_.end(), static_cast<float>(params_.granule.el_mv));
  std::fill(gc_refractory_.begin(), gc_refractory_.end(), 0);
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
  history_head_ = history_size_ = 0;
}

void CerebellarNetwork::step(std::span<const std::uint32_t> mf_spikes,
                             std::span<const std::uint32_t> cf_spikes) noexcept {
  last_ = {};
  gc_spike_count_ = 0;
  std::fill(dcn_spikes_.begin(), dcn_spikes_.end(), std::uint8_t{0});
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
    integrate_granule(s);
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

void CerebellarNetwork::deliver(std::int64_t s) noexcept {
  const auto& w = params_.weights;
  const auto& pl = params_.plasticity;
  for (std::uint32_t m : mf_line_.due(s)) {
    mf_trace_ns_[m] += w.mf_gc_ns;
    dcn_mf_ampa_ns_ += w.mf_dcn_ns;
  }
  mf_line_.clear(s);

  const auto cfs = cf_line_.due(s);
  for (std::uint32_t i : cfs) {
    pc_ampa_ns_[i] += w.cf_pc_ns;
    dcn_ampa_ns_[i] += w.cf_dcn_ampa_ns;
    dcn_nmda_ns_[i] += w.cf_dcn_nmda_ns;
  }

  // A PF spike is transmitted with the weight it finds, then potentiates it (eq. 15).
  const std::size_t n_pc = shape_.pc_count();
  const auto ltp = static_cast<float>(pl.ltp_ns);
  const auto w_max = static_cast<float>(w.pf_pc_max_ns);
  double* const g = pc_ampa_ns_.data();
  for (std::uint32_t gc : pf_line_.due(s)) {
    float* const row = weights_.data() + static_cast<std::size_t>(gc) * n_pc;
    for (std::size_t i = 0; i < n_pc; ++i) g[i] += row[i];
    if (pl.learning)
      for (std::size_t i = 0; i < n_pc; ++i) row[i] = std::min(row[i] + ltp, w_max);
    const PfArrival& oldest = history_[history_head_];
    if (history_size_ == history_.size() && static_cast<std::size_t>(s - oldest.substep) <= ltd_max_lag_)
      ++ltd_overflows_;
    history_[history_head_] = {gc, s};
    history_head_ = (history_head_ + 1) % history_.size();
    history_size_ = std::min(history_size_ + 1, history_.size());
  }
  pf_line_.clear(s);

  if (pl.learning && !cfs.empty()) depress(s, cfs);
  cf_line_.clear(s);

  for (std::uint32_t i : pc_line_.due(s)) dcn_gaba_ns_[i] += w.pc_dcn_ns;
  pc_line_.clear(s);
}

// Eq. 16: each CF spike onto PC i depresses w[gc][i] by beta * sum of k over gc's PF arrivals.
void CerebellarNetwork::depress(std::int64_t s, std::span<const std::uint32_t> pcs) noexcept {
  const std::size_t n_pc = shape_.pc_count();
  const auto w_min = static_cast<float>(params_.weights.pf_pc_min_ns);
  std::size_t at = history_head_;
  for (std::size_t n = 0; n < history_size_; ++n) {
    at = (at == 0 ? history_.size() : at) - 1;
    const PfArrival& pf = history_[at];
    const auto lag = static_cast<std::size_t>(s - pf.substep);
    if (lag > ltd_max_lag_) break;
    if (lag < ltd_min_lag_) continue;
    const auto dw = static_cast<float>(ltd_kernel_[lag]);
    float* const row = weights_.data() + static_cast<std::size_t>(pf.gc) * n_pc;
    for (std::uint32_t i : pcs) row[i] = std::max(row[i] + dw, w_min);
  }
}

void CerebellarNetwork::integrate_granule(std::int64_t s) noexcept {
  const LifParams& p = params_.granule;
  const double dt = params_.substep_ms;
  const std::size_t M = shape_.mf_per_variable, MM = M * M;
  // LifStepper's exponential Euler with G = gL + the four fibres' substep means; the
  // membrane factor e^{-dt G / C} is the product of per-fibre factors, so only pairs are
  // tabulated here and each cell costs one division.
  const double leak = std::exp(-dt * p.gl_ns / p.c_pf);
  for (std::size_t j = 0; j < shape_.joints; ++j) {
    double* h = mf_trace_ns_.data() + j * shape_.mf_per_joint();
    double mean[4 * 40], factor[4 * 40];  // mf_per_variable <= 40 (read_settings, checked below)
    for (std::size_t m = 0; m < 4 * M; ++m) {
      mean[m] = h[m] * granule_.ampa.mean;
      factor[m] = std::exp(-dt * mean[m] / p.c_pf);
      h[m] *= granule_.ampa.decay;
    }
    for (std::size_t x = 0; x < M; ++x)
      for (std::size_t y = 0; y < M; ++y) {
        const std::size_t k = j * MM + x * M + y;
        pair_ab_ns_[k] = static_cast<float>(mean[x] + mean[M + y]);
        pair_ab_factor_[k] = static_cast<float>(leak * factor[x] * factor[M + y]);
        pair_cd_ns_[k] = static_cast<float>(mean[2 * M + x] + mean[3 * M + y]);
        pair_cd_factor_[k] = static_cast<float>(factor[2 * M + x] * factor[3 * M + y]);
      }
  }
  const auto gl = static_cast<float>(p.gl_ns), gl_el = static_cast<float>(p.gl_ns * p.el_mv);
  const auto e_exc = static_cast<float>(p.e_exc_mv), el = static_cast<float>(p.el_mv);
  const auto vthr = static_cast<float>(p.vthr_mv);
  const std::int32_t refractory = granule_.refractory_substeps;
  const std::int64_t due = s + 1 + delay_substeps_;
  for (std::size_t ab = 0; ab < shape_.joints * MM; ++ab) {
    const std::size_t j = ab / MM;
    const float g_ab = pair_ab_ns_[ab], f_ab = pair_ab_factor_[ab];
    const float* g_cd = pair_cd_ns_.data() + j * MM;
    const float* f_cd = pair_cd_factor_.data() + j * MM;
    float* v = gc_v_mv_.data() + ab * MM;
    std::int32_t* r = gc_refractory_.data() + ab * MM;
    std::int32_t above = 0;
    for (std::size_t k = 0; k < MM; ++k) {  // branch-free, so it vectorises
      const float g = g_ab + g_cd[k];
      const float v_inf = (gl_el + g * e_exc) / (gl + g);
      const float v_new = v_inf + (v[k] - v_inf) * (f_ab * f_cd[k]);
      const std::int32_t held = r[k] > 0;
      v[k] = held ? el : v_new;
      r[k] -= held;
      above += v[k] >= vthr;
    }
    if (above == 0) continue;
    for (std::size_t k = 0; k < MM; ++k) {
      if (v[k] < vthr) continue;
      const auto gc = static_cast<std::uint32_t>(ab * MM + k);
      v[k] = el;
      r[k] = refractory;
      pf_line_.push(due, gc);
      if (gc_spike_count_ < gc_spikes_.size()) gc_spikes_[gc_spike_count_++] = {gc, s};
      ++last_.gc;
    }
  }
}

void CerebellarNetwork::integrate_purkinje(std::int64_t s) noexcept {
  const std::int64_t due = s + 1 + delay_substeps_;
  for (std::size_t i = 0; i < pc_v_mv_.size(); ++i) {
    double no_nmda = 0.0, no_gaba = 0.0;
    if (purkinje_.advance(pc_v_mv_[i], pc_ampa_ns_[i], no_nmda, no_gaba, pc_refractory_[i])) {
      pc_line_.push(due, static_cast<std::uint32_t>(i));
      ++last_.pc;
    }
  }
}

void CerebellarNetwork::integrate_dcn() noexcept {
  const double mf_mean = dcn_mf_ampa_ns_ * dcn_.ampa.mean;
  dcn_mf_ampa_ns_ *= dcn_.ampa.decay;
  for (std::size_t i = 0; i < dcn_v_mv_.size(); ++i) {
    if (dcn_.advance(dcn_v_mv_[i], dcn_ampa_ns_[i], dcn_nmda_ns_[i], dcn_gaba_ns_[i], dcn_refractory_[i], mf_mean)) {
      ++dcn_spikes_[i];
      ++last_.dcn;
    }
  }
}

}  // namespace purkinje::cerebellar
