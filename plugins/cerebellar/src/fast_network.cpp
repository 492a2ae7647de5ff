#include "purkinje/cerebellar/fast_network.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "purkinje/cerebellar/branchless_exp.hpp"
#include "purkinje/cerebellar/network_checks.hpp"
#include "purkinje/cerebellar/stdp_kernel.hpp"

namespace purkinje::cerebellar {
namespace {

LtdHistory make_ltd(const NetworkShape& shape, const NetworkParams& params) {
  const auto& pl = params.plasticity;
  const double dt = params.substep_ms;
  const auto max_lag = static_cast<std::size_t>(std::floor(pl.ltd_window_ms / dt));
  const auto min_lag = static_cast<std::size_t>(std::floor(pl.ltd_dk_ms / dt)) + 1;
  std::vector<double> kernel(max_lag + 1, 0.0);
  for (std::size_t lag = 0; lag <= max_lag; ++lag)
    kernel[lag] = pl.ltd_ns * ltd_kernel(-static_cast<double>(lag) * dt, pl.ltd_tau_ms, pl.ltd_dk_ms);
  return LtdHistory(pl.ltd_history_capacity, std::move(kernel), min_lag, shape.gc_count(), shape.pc_count(),
                    static_cast<float>(params.weights.pf_pc_min_ns));
}

// LifStepper::advance for n cells, branch-free so GCC vectorises it (restrict parameters:
// GCC gives up on run-time alias checks between six arrays). Refractory substeps and the
// spike flags are doubles holding whole numbers, so every lane has one width.
// A decaying conductance reaches subnormal numbers, whose arithmetic is ~100x slower, in
// under a second without input; below 1e-200 nS it is zero for any potential we resolve.
inline double flush_tiny(double g_ns) noexcept { return g_ns < 1e-200 ? 0.0 : g_ns; }

// One reciprocal per cell: with NMDA block 1/B and v_inf = num/g_total, r = 1/(B D) where
// D = B g_total gives both (1/B = D r, 1/g_total = B^2 r); the potentials move by rounding only.
template <bool nmda_gaba>
[[gnu::always_inline]] inline void advance_cells(const LifStepper& cell, double shared_ampa_mean_ns, std::size_t n,
                                                double* __restrict v, double* __restrict ampa, double* __restrict nmda,
                                                double* __restrict gaba, double* __restrict refractory,
                                                double* __restrict fired) noexcept {
  const LifParams& p = cell.p;
  const double am = cell.ampa.mean, ad = cell.ampa.decay, nm = cell.nmda.mean, nd = cell.nmda.decay;
  const double gm = cell.gaba.mean, gd = cell.gaba.decay;
  const double gl = p.gl_ns, gl_el = p.gl_ns * p.el_mv, el = p.el_mv, e_exc = p.e_exc_mv, e_inh = p.e_inh_mv;
  const double vthr = p.vthr_mv, minus_dt_over_c = -cell.dt_ms / p.c_pf;
  const auto held_substeps = static_cast<double>(cell.refractory_substeps);
  for (std::size_t i = 0; i < n; ++i) {
    const double ga = ampa[i] * am + shared_ampa_mean_ns;
    double g_total, v_inf;
    if constexpr (nmda_gaba) {
      const double block_inv = 1.0 + branchless_exp(-0.062 * v[i]) * (1.2 / 3.57);  // 1 / nmda_block()
      const double n_open = nmda[i] > 0.0 ? nmda[i] * nm : 0.0;
      const double gg = gaba[i] * gm;
      const double g_rest = gl + ga + gg;
      const double d = g_rest * block_inv + n_open;  // g_total * block_inv
      const double r = 1.0 / (block_inv * d);
      const double gn = n_open * d * r;
      g_total = g_rest + gn;
      v_inf = (gl_el + (ga + gn) * e_exc + gg * e_inh) * (block_inv * block_inv * r);
      nmda[i] = flush_tiny(nmda[i] * nd);
      gaba[i] = flush_tiny(gaba[i] * gd);
    } else {
      g_total = gl + ga;
      v_inf = (gl_el + ga * e_exc) / g_total;
    }
    ampa[i] = flush_tiny(ampa[i] * ad);
    const double v_new = v_inf + (v[i] - v_inf) * branchless_exp(minus_dt_over_c * g_total);
    const double held = refractory[i] > 0.0 ? 1.0 : 0.0;
    const double above = v_new >= vthr ? 1.0 : 0.0;
    const double fire = above - above * held;
    v[i] = held + fire > 0.0 ? el : v_new;
    refractory[i] = refractory[i] - held + fire * held_substeps;
    fired[i] = fire;
  }
}

// One loop per cell type (no branch on the type inside it), each compiled on x86-64 for
// AVX-512, AVX2 and the baseline; the loader picks the widest this CPU has.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_THREAD__)  // TSan cannot run ifunc resolvers
#define PURKINJE_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PURKINJE_SIMD_CLONES
#endif

PURKINJE_SIMD_CLONES void advance_purkinje_cells(
    const LifStepper& cell, std::size_t n, double* __restrict v, double* __restrict ampa,
    double* __restrict refractory, double* __restrict fired) noexcept {
  advance_cells<false>(cell, 0.0, n, v, ampa, nullptr, nullptr, refractory, fired);
}

PURKINJE_SIMD_CLONES void advance_dcn_cells(
    const LifStepper& cell, double shared_ampa_mean_ns, std::size_t n, double* __restrict v, double* __restrict ampa,
    double* __restrict nmda, double* __restrict gaba, double* __restrict refractory, double* __restrict fired) noexcept {
  advance_cells<true>(cell, shared_ampa_mean_ns, n, v, ampa, nmda, gaba, refractory, fired);
}

// Adds the flags (0.0 or 1.0) to per-cell counts and returns their sum: branch-free, for a
// layer whose spikes are only counted (the DCN fires in ~6 % of its cell substeps).
PURKINJE_SIMD_CLONES std::uint32_t count_fired(std::size_t n, const double* __restrict fired,
                                               std::uint8_t* __restrict counts) noexcept {
  std::uint32_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = static_cast<std::int32_t>(fired[i]);
    counts[i] = static_cast<std::uint8_t>(counts[i] + f);
    total += static_cast<std::uint32_t>(f);
  }
  return total;
}

// Calls on_fire(i) for each set flag (0.0 or 1.0), ascending; a few percent of the cells
// fire per substep, so 8 silent flags at a time are skipped with one OR of their bits.
template <class OnFire>
inline void for_each_fired(const double* fired, std::size_t n, OnFire&& on_fire) noexcept {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t any = 0;
    for (std::size_t k = 0; k < 8; ++k) any |= std::bit_cast<std::uint64_t>(fired[i + k]);
    if (any == 0) continue;  // +0.0 only: a flag is never -0.0
    for (std::size_t k = i; k < i + 8; ++k)
      if (fired[k] != 0.0) on_fire(k);
  }
  for (; i < n; ++i)
    if (fired[i] != 0.0) on_fire(i);
}

}  // namespace

FastCerebellarNetwork::FastCerebellarNetwork(const NetworkShape& shape, const NetworkParams& params)
    : shape_(shape), params_(params) {
  const NetworkTiming timing = check_network(shape, params);
  substeps_per_step_ = timing.substeps_per_step;
  delay_substeps_ = timing.delay_substeps;
  const double dt = params.substep_ms;
  purkinje_ = LifStepper(params.purkinje, dt);
  dcn_ = LifStepper(params.dcn, dt);
  granule_ = GranuleClasses(shape, LifStepper(params.granule, dt), params.weights.mf_gc_ns);

  const std::size_t n_mf = shape.mf_count(), n_gc = shape.gc_count(), n_pc = shape.pc_count();
  pc_v_mv_.assign(n_pc, params.purkinje.el_mv);
  pc_ampa_ns_.assign(n_pc, 0.0);
  pc_refractory_.assign(n_pc, 0);
  dcn_v_mv_.assign(n_pc, params.dcn.el_mv);
  dcn_ampa_ns_.assign(n_pc, 0.0);
  dcn_nmda_ns_.assign(n_pc, 0.0);
  dcn_gaba_ns_.assign(n_pc, 0.0);
  dcn_refractory_.assign(n_pc, 0);
  fired_.assign(n_pc, 0);
  weights_.assign(n_gc * n_pc, static_cast<float>(params.weights.pf_pc_init_ns));

  const auto delay = static_cast<std::size_t>(delay_substeps_);
  mf_line_ = SpikeDelayLine(delay, n_mf);
  cf_line_ = SpikeDelayLine(delay, n_pc);
  pf_line_ = SpikeDelayLine(delay, n_gc);
  pc_line_ = SpikeDelayLine(delay, n_pc);
  ltd_ = make_ltd(shape, params);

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
    float* const row = weights_.data() + static_cast<std::size_t>(gc) * n_pc;
    for (std::size_t i = 0; i < n_pc; ++i) g[i] += row[i];
    if (pl.learning)
      for (std::size_t i = 0; i < n_pc; ++i) row[i] = std::min(row[i] + ltp, w_max);
    ltd_.record(gc, s);
  }
  pf_line_.clear(s);

  if (pl.learning && !cfs.empty()) ltd_.depress(s, cfs, weights_.data());
  cf_line_.clear(s);

  for (std::uint32_t i : pc_line_.due(s)) dcn_gaba_ns_[i] += w.pc_dcn_ns;
  pc_line_.clear(s);
}

void FastCerebellarNetwork::integrate_purkinje(std::int64_t s) noexcept {
  const std::size_t n = pc_v_mv_.size();
  advance_purkinje_cells(purkinje_, n, pc_v_mv_.data(), pc_ampa_ns_.data(), pc_refractory_.data(), fired_.data());
  const std::int64_t due = s + 1 + delay_substeps_;
  for_each_fired(fired_.data(), n, [&](std::size_t i) {
    pc_line_.push(due, static_cast<std::uint32_t>(i));
    ++last_.pc;
  });
}

void FastCerebellarNetwork::integrate_dcn() noexcept {
  const double mf_mean = dcn_mf_ampa_ns_ * dcn_.ampa.mean;
  dcn_mf_ampa_ns_ *= dcn_.ampa.decay;
  const std::size_t n = dcn_v_mv_.size();
  advance_dcn_cells(dcn_, mf_mean, n, dcn_v_mv_.data(), dcn_ampa_ns_.data(), dcn_nmda_ns_.data(), dcn_gaba_ns_.data(),
                    dcn_refractory_.data(), fired_.data());
  last_.dcn += count_fired(n, fired_.data(), dcn_spikes_.data());
}

}  // namespace purkinje::cerebellar
