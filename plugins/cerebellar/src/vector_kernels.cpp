#include "purkinje/cerebellar/vector_kernels.hpp"

#include <algorithm>
#include <bit>

#include "purkinje/cerebellar/branchless_exp.hpp"

namespace purkinje::cerebellar {

#if defined(PURKINJE_AVX512_KERNELS)
const VectorKernels& avx512_kernels() noexcept;  // vector_kernels_avx512.cpp
#endif

namespace {

// The PC and DCN loops are compiled on x86-64 for AVX-512, AVX2 and the baseline; the loader
// picks the widest this CPU has.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_THREAD__)  // TSan cannot run ifunc resolvers
#define PURKINJE_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PURKINJE_SIMD_CLONES
#endif

// No multiply feeds an add, so every clone gives the scalar loop's bits.
PURKINJE_SIMD_CLONES void tabulate_pairs(std::size_t M, double leak, const double* __restrict mean,
                                         const double* __restrict factor, float* __restrict g_ab,
                                         float* __restrict f_ab, float* __restrict g_cd,
                                         float* __restrict f_cd) noexcept {
  for (std::size_t x = 0; x < M; ++x)
    for (std::size_t y = 0; y < M; ++y) {
      const std::size_t k = x * M + y;
      g_ab[k] = static_cast<float>(mean[x] + mean[M + y]);
      f_ab[k] = static_cast<float>(leak * factor[x] * factor[M + y]);
      g_cd[k] = static_cast<float>(mean[2 * M + x] + mean[3 * M + y]);
      f_cd[k] = static_cast<float>(factor[2 * M + x] * factor[3 * M + y]);
    }
}

// The reference's cell update (CerebellarNetwork::integrate_granule), once per class.
std::size_t advance_granule_classes(const GranuleStep& p, std::size_t n, float* v, std::int32_t* r,
                                    const std::uint32_t* ab, const std::uint32_t* cd, std::uint32_t* fired) noexcept {
  const float gl = p.gl, gl_el = p.gl_el, e_exc = p.e_exc, el = p.el, vthr = p.vthr;
  std::size_t n_fired = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float g_ab = p.g_ab[ab[i]], f_ab = p.f_ab[ab[i]];
    const float g = g_ab + p.g_cd[cd[i]];
    const float v_inf = (gl_el + g * e_exc) / (gl + g);
    const float v_new = v_inf + (v[i] - v_inf) * (f_ab * p.f_cd[cd[i]]);
    const std::int32_t held = r[i] > 0;
    v[i] = held ? el : v_new;
    r[i] -= held;
    if (v[i] >= vthr) fired[n_fired++] = static_cast<std::uint32_t>(i);
  }
  return n_fired;
}

// No early exit, so the clones check 8 or 16 rows per instruction.
PURKINJE_SIMD_CLONES bool any_row_left_its_group(std::size_t n, const float* __restrict g, const float* __restrict f,
                                                 const std::uint32_t* __restrict first_row) noexcept {
  std::uint32_t diff = 0;
  for (std::size_t k = 0; k < n; ++k)
    diff |= (std::bit_cast<std::uint32_t>(g[k]) ^ std::bit_cast<std::uint32_t>(g[first_row[k]])) |
            (std::bit_cast<std::uint32_t>(f[k]) ^ std::bit_cast<std::uint32_t>(f[first_row[k]]));
  return diff != 0;
}

void relabel(std::size_t n, std::uint32_t* cells, const std::uint32_t* to, std::uint32_t first, std::size_t) noexcept {
  for (std::size_t k = 0; k < n; ++k) cells[k] = to[cells[k] - first];
}

PURKINJE_SIMD_CLONES void transmit_parallel_fibre(std::size_t n, float* __restrict w, double* __restrict g, float ltp,
                                                  float w_max, bool learning) noexcept {
  if (!learning) {
    for (std::size_t i = 0; i < n; ++i) g[i] += w[i];
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    g[i] += w[i];
    w[i] = std::min(w[i] + ltp, w_max);
  }
}

// A cell's arrivals in order on one row's synapses of the spiking PCs, each as the
// reference's w = max(w + dw, w_min), all synapses in one vector operation.
PURKINJE_SIMD_CLONES void depress_synapses(float* __restrict w, std::size_t lanes, const float* __restrict dws,
                                           std::size_t n_dws, float w_min) noexcept {
  for (std::size_t a = 0; a < n_dws; ++a) {
    const float dw = dws[a];
    for (std::size_t k = 0; k < lanes; ++k) w[k] = std::max(w[k] + dw, w_min);
  }
}

constexpr std::size_t kLanes = 16;  // the widest vector (AVX-512) in floats

// PCs of whole micro-complexes (a burst: one range) are depressed where they lie; others are
// gathered a batch of rows at a time (padded to whole vectors; the spare lanes are computed
// and never stored): the gathers' loads are independent, so their cache misses overlap, and
// the lines stay in L1 until the synapses are stored back.
void depress_rows(float* weights, std::size_t row_stride, const LtdRow* rows, std::size_t n_rows,
                  const std::uint32_t* pcs, std::size_t n, const float* dws, float w_min, float* scratch,
                  std::size_t scratch_size) noexcept {
  const auto row_of = [&](const LtdRow& r) { return weights + static_cast<std::size_t>(r.gc) * row_stride; };
  if (pcs[n - 1] - pcs[0] + 1 == n) {
    for (std::size_t c = 0; c < n_rows; ++c)
      depress_synapses(row_of(rows[c]) + pcs[0], n, dws + rows[c].first_dw, rows[c].n_dws, w_min);
    return;
  }
  const std::size_t lanes = (n + kLanes - 1) / kLanes * kLanes, batch = scratch_size / lanes;
  for (std::size_t c0 = 0; c0 < n_rows; c0 += batch) {
    const std::size_t c1 = std::min(n_rows, c0 + batch);
    for (std::size_t c = c0; c < c1; ++c) {
      const float* row = row_of(rows[c]);
      float* to = scratch + (c - c0) * lanes;
      for (std::size_t k = 0; k < n; ++k) to[k] = row[pcs[k]];
    }
    for (std::size_t c = c0; c < c1; ++c)
      depress_synapses(scratch + (c - c0) * lanes, lanes, dws + rows[c].first_dw, rows[c].n_dws, w_min);
    for (std::size_t c = c0; c < c1; ++c) {
      float* row = row_of(rows[c]);
      const float* from = scratch + (c - c0) * lanes;
      for (std::size_t k = 0; k < n; ++k) row[pcs[k]] = from[k];
    }
  }
}

// A decaying conductance reaches subnormal numbers, whose arithmetic is ~100x slower, in
// under a second without input; below 1e-200 nS it is zero for any potential we resolve.
inline double flush_tiny(double g_ns) noexcept { return g_ns < 1e-200 ? 0.0 : g_ns; }

// LifStepper::advance for n cells, branch-free so GCC vectorises it (restrict parameters:
// GCC gives up on run-time alias checks between six arrays). Refractory substeps and the
// spike flags are doubles holding whole numbers, so every lane has one width.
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

PURKINJE_SIMD_CLONES void advance_purkinje_flags(const LifStepper& cell, std::size_t n, double* __restrict v,
                                                 double* __restrict ampa, double* __restrict refractory,
                                                 double* __restrict fired) noexcept {
  advance_cells<false>(cell, 0.0, n, v, ampa, nullptr, nullptr, refractory, fired);
}

PURKINJE_SIMD_CLONES void advance_dcn_flags(const LifStepper& cell, double shared_ampa_mean_ns, std::size_t n,
                                            double* __restrict v, double* __restrict ampa, double* __restrict nmda,
                                            double* __restrict gaba, double* __restrict refractory,
                                            double* __restrict fired) noexcept {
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

// The indices of the set flags (0.0 or 1.0), ascending; a few percent of the cells fire per
// substep, so 8 silent flags at a time are skipped with one OR of their bits.
std::size_t fired_indices(const double* fired, std::size_t n, std::uint32_t* out) noexcept {
  std::size_t i = 0, n_out = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t any = 0;
    for (std::size_t k = 0; k < 8; ++k) any |= std::bit_cast<std::uint64_t>(fired[i + k]);
    if (any == 0) continue;  // +0.0 only: a flag is never -0.0
    for (std::size_t k = i; k < i + 8; ++k)
      if (fired[k] != 0.0) out[n_out++] = static_cast<std::uint32_t>(k);
  }
  for (; i < n; ++i)
    if (fired[i] != 0.0) out[n_out++] = static_cast<std::uint32_t>(i);
  return n_out;
}

std::size_t advance_purkinje_cells(const LifStepper& cell, std::size_t n, double* v, double* ampa, double* refractory,
                                   std::uint32_t* fired, double* scratch) noexcept {
  advance_purkinje_flags(cell, n, v, ampa, refractory, scratch);
  return fired_indices(scratch, n, fired);
}

std::uint32_t advance_dcn_cells(const LifStepper& cell, double shared_ampa_mean_ns, std::size_t n, double* v,
                                double* ampa, double* nmda, double* gaba, double* refractory, std::uint8_t* counts,
                                double* scratch) noexcept {
  advance_dcn_flags(cell, shared_ampa_mean_ns, n, v, ampa, nmda, gaba, refractory, scratch);
  return count_fired(n, scratch, counts);
}

void exp_values(std::size_t n, const double* x, double* y) noexcept {
  for (std::size_t i = 0; i < n; ++i) y[i] = branchless_exp(x[i]);
}

const VectorKernels kPortable{"portable",
                              tabulate_pairs,
                              advance_granule_classes,
                              any_row_left_its_group,
                              relabel,
                              transmit_parallel_fibre,
                              depress_rows,
                              advance_purkinje_cells,
                              advance_dcn_cells,
                              exp_values};

}  // namespace

const VectorKernels& portable_kernels() noexcept { return kPortable; }

const VectorKernels& best_kernels() noexcept {
#if defined(PURKINJE_AVX512_KERNELS)
  if (__builtin_cpu_supports("avx512f")) return avx512_kernels();
#endif
  return kPortable;
}

}  // namespace purkinje::cerebellar
