// The kernels of vector_kernels.hpp with AVX-512 intrinsics. Built on x86-64 only, each
// function for avx512f alone (the rest of the program stays baseline), and with
// -ffp-contract=off: in the granule update a multiply feeding an add stays two roundings, as
// in the portable loop the baseline compiler emits, so both give the same bits. The PC and
// DCN loops ask for their fused multiply-adds explicitly.
// GCC 12's AVX-512 headers pass _mm512_undefined_pd() as the unused source of unmasked
// operations, which -Wmaybe-uninitialized reports inside every caller (GCC bug 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include "purkinje/cerebellar/vector_kernels.hpp"

namespace purkinje::cerebellar {
namespace {

#define PURKINJE_AVX512 __attribute__((target("avx512f")))

PURKINJE_AVX512 inline __mmask16 tail_mask16(std::size_t left) noexcept {
  return left >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1u << left) - 1u);
}
PURKINJE_AVX512 inline __mmask8 tail_mask8(std::size_t left) noexcept {
  return left >= 8 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << left) - 1u);
}

// Writes the indices base + k of the set bits k of m, ascending.
inline std::size_t append_set_bits(unsigned m, std::size_t base, std::uint32_t* out) noexcept {
  std::size_t n = 0;
  for (; m != 0; m &= m - 1) out[n++] = static_cast<std::uint32_t>(base + static_cast<unsigned>(__builtin_ctz(m)));
  return n;
}

// Tables of up to 128 entries (of 4 bytes) held in 8 registers: a look-up is four
// two-register permutes and three blends, where a gather of 16 costs several times that.
constexpr std::size_t kTableEntries = 128;

struct Table128 {
  __m512i part[8];
};

PURKINJE_AVX512 inline Table128 load_table(const void* values, std::size_t n) noexcept {
  Table128 t;
  const auto* p = static_cast<const std::uint32_t*>(values);
  for (std::size_t b = 0; b < 8; ++b)
    t.part[b] = 16 * b < n ? _mm512_maskz_loadu_epi32(tail_mask16(n - 16 * b), p + 16 * b) : _mm512_setzero_si512();
  return t;
}

PURKINJE_AVX512 inline __m512i look_up(const Table128& t, __m512i index) noexcept {
  const __m512i a = _mm512_permutex2var_epi32(t.part[0], index, t.part[1]);
  const __m512i b = _mm512_permutex2var_epi32(t.part[2], index, t.part[3]);
  const __m512i c = _mm512_permutex2var_epi32(t.part[4], index, t.part[5]);
  const __m512i d = _mm512_permutex2var_epi32(t.part[6], index, t.part[7]);
  const __mmask16 bit5 = _mm512_test_epi32_mask(index, _mm512_set1_epi32(32));
  const __mmask16 bit6 = _mm512_test_epi32_mask(index, _mm512_set1_epi32(64));
  return _mm512_mask_blend_epi32(bit6, _mm512_mask_blend_epi32(bit5, a, b), _mm512_mask_blend_epi32(bit5, c, d));
}

PURKINJE_AVX512 inline __m512 look_up_ps(const Table128& t, __m512i index) noexcept {
  return _mm512_castsi512_ps(look_up(t, index));
}

// Two halves of 8 floats into one register of 16.
PURKINJE_AVX512 inline __m512 join(__m256 low, __m256 high) noexcept {
  return _mm512_castpd_ps(_mm512_insertf64x4(_mm512_castps_pd(_mm512_castps256_ps512(low)), _mm256_castps_pd(high), 1));
}

// Up to 16 fields per variable: a row of pair values (one x, every y) is one store.
PURKINJE_AVX512 void tabulate_pairs(std::size_t M, double leak, const double* mean, const double* factor, float* g_ab,
                                    float* f_ab, float* g_cd, float* f_cd) noexcept {
  if (M > 16) {
    portable_kernels().tabulate_pairs(M, leak, mean, factor, g_ab, f_ab, g_cd, f_cd);
    return;
  }
  const __mmask8 low = tail_mask8(M), high = M > 8 ? tail_mask8(M - 8) : static_cast<__mmask8>(0);
  const __mmask16 row = tail_mask16(M);
  // The y operands (fibres b and d), in two halves of 8.
  const __m512d mean_b0 = _mm512_maskz_loadu_pd(low, mean + M), mean_b1 = _mm512_maskz_loadu_pd(high, mean + M + 8);
  const __m512d factor_b0 = _mm512_maskz_loadu_pd(low, factor + M);
  const __m512d factor_b1 = _mm512_maskz_loadu_pd(high, factor + M + 8);
  const __m512d mean_d0 = _mm512_maskz_loadu_pd(low, mean + 3 * M);
  const __m512d mean_d1 = _mm512_maskz_loadu_pd(high, mean + 3 * M + 8);
  const __m512d factor_d0 = _mm512_maskz_loadu_pd(low, factor + 3 * M);
  const __m512d factor_d1 = _mm512_maskz_loadu_pd(high, factor + 3 * M + 8);
  for (std::size_t x = 0; x < M; ++x) {
    const __m512d a = _mm512_set1_pd(mean[x]), leak_a = _mm512_set1_pd(leak * factor[x]);
    const __m512d c = _mm512_set1_pd(mean[2 * M + x]), factor_c = _mm512_set1_pd(factor[2 * M + x]);
    const std::size_t k = x * M;
    _mm512_mask_storeu_ps(g_ab + k, row, join(_mm512_cvtpd_ps(_mm512_add_pd(a, mean_b0)), _mm512_cvtpd_ps(_mm512_add_pd(a, mean_b1))));
    _mm512_mask_storeu_ps(f_ab + k, row, join(_mm512_cvtpd_ps(_mm512_mul_pd(leak_a, factor_b0)), _mm512_cvtpd_ps(_mm512_mul_pd(leak_a, factor_b1))));
    _mm512_mask_storeu_ps(g_cd + k, row, join(_mm512_cvtpd_ps(_mm512_add_pd(c, mean_d0)), _mm512_cvtpd_ps(_mm512_add_pd(c, mean_d1))));
    _mm512_mask_storeu_ps(f_cd + k, row, join(_mm512_cvtpd_ps(_mm512_mul_pd(factor_c, factor_d0)), _mm512_cvtpd_ps(_mm512_mul_pd(factor_c, factor_d1))));
  }
}

PURKINJE_AVX512 std::size_t advance_granule_classes(const GranuleStep& p, std::size_t n, float* v, std::int32_t* r,
                                                    const std::uint32_t* ab, const std::uint32_t* cd,
                                                    std::uint32_t* fired) noexcept {
  const __m512 gl = _mm512_set1_ps(p.gl), gl_el = _mm512_set1_ps(p.gl_el), e_exc = _mm512_set1_ps(p.e_exc);
  const __m512 el = _mm512_set1_ps(p.el), vthr = _mm512_set1_ps(p.vthr);
  const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi32(1);
  const bool in_registers = p.pairs <= kTableEntries;
  Table128 t_g_ab{}, t_f_ab{}, t_g_cd{}, t_f_cd{};
  if (in_registers) {
    t_g_ab = load_table(p.g_ab, p.pairs);
    t_f_ab = load_table(p.f_ab, p.pairs);
    t_g_cd = load_table(p.g_cd, p.pairs);
    t_f_cd = load_table(p.f_cd, p.pairs);
  }
  std::size_t n_fired = 0;
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 m = tail_mask16(n - i);
    const __m512i i_ab = _mm512_maskz_loadu_epi32(m, ab + i), i_cd = _mm512_maskz_loadu_epi32(m, cd + i);
    __m512 g_ab, f_ab, g_cd, f_cd;
    if (in_registers) {
      g_ab = look_up_ps(t_g_ab, i_ab);
      f_ab = look_up_ps(t_f_ab, i_ab);
      g_cd = look_up_ps(t_g_cd, i_cd);
      f_cd = look_up_ps(t_f_cd, i_cd);
    } else {
      g_ab = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m, i_ab, p.g_ab, 4);
      f_ab = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m, i_ab, p.f_ab, 4);
      g_cd = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m, i_cd, p.g_cd, 4);
      f_cd = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m, i_cd, p.f_cd, 4);
    }
    const __m512 g = _mm512_add_ps(g_ab, g_cd);
    const __m512 v_inf = _mm512_div_ps(_mm512_add_ps(gl_el, _mm512_mul_ps(g, e_exc)), _mm512_add_ps(gl, g));
    const __m512 v_old = _mm512_maskz_loadu_ps(m, v + i);
    const __m512 v_new = _mm512_add_ps(v_inf, _mm512_mul_ps(_mm512_sub_ps(v_old, v_inf), _mm512_mul_ps(f_ab, f_cd)));
    const __m512i r_old = _mm512_maskz_loadu_epi32(m, r + i);
    const __mmask16 held = _mm512_cmpgt_epi32_mask(r_old, zero);
    const __m512 v_out = _mm512_mask_blend_ps(held, v_new, el);
    _mm512_mask_storeu_ps(v + i, m, v_out);
    _mm512_mask_storeu_epi32(r + i, m, _mm512_mask_sub_epi32(r_old, held, r_old, one));
    const __mmask16 above = _mm512_mask_cmp_ps_mask(m, v_out, vthr, _CMP_GE_OQ);
    if (above != 0) n_fired += append_set_bits(above, i, fired + n_fired);
  }
  return n_fired;
}

PURKINJE_AVX512 bool any_row_left_its_group(std::size_t n, const float* g, const float* f,
                                            const std::uint32_t* first_row) noexcept {
  const bool in_registers = n <= kTableEntries;
  Table128 t_g{}, t_f{};
  if (in_registers) {
    t_g = load_table(g, n);
    t_f = load_table(f, n);
  }
  __m512i diff = _mm512_setzero_si512();
  for (std::size_t k = 0; k < n; k += 16) {
    const __mmask16 m = tail_mask16(n - k);
    const __m512i first = _mm512_maskz_loadu_epi32(m, first_row + k);
    const __m512i g_first = in_registers ? look_up(t_g, first) : _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), m, first, g, 4);
    const __m512i f_first = in_registers ? look_up(t_f, first) : _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), m, first, f, 4);
    const __m512i g_row = _mm512_maskz_loadu_epi32(m, g + k), f_row = _mm512_maskz_loadu_epi32(m, f + k);
    diff = _mm512_or_si512(diff, _mm512_maskz_xor_epi32(m, g_row, g_first));
    diff = _mm512_or_si512(diff, _mm512_maskz_xor_epi32(m, f_row, f_first));
  }
  return _mm512_test_epi32_mask(diff, diff) != 0;
}

PURKINJE_AVX512 void relabel(std::size_t n, std::uint32_t* cells, const std::uint32_t* to, std::uint32_t first,
                             std::size_t slots) noexcept {
  if (slots > kTableEntries) {  // gathers are no faster than this here
    for (std::size_t k = 0; k < n; ++k) cells[k] = to[cells[k] - first];
    return;
  }
  const Table128 t = load_table(to, slots);
  const __m512i base = _mm512_set1_epi32(static_cast<int>(first));
  for (std::size_t k = 0; k < n; k += 16) {
    const __mmask16 m = tail_mask16(n - k);
    const __m512i local = _mm512_sub_epi32(_mm512_maskz_loadu_epi32(m, cells + k), base);
    _mm512_mask_storeu_epi32(cells + k, m, look_up(t, local));
  }
}

// Up to 32 PCs spiking (the usual ~23 of a step) outside one range: a row's synapses of
// them are gathered into two registers, take the cell's updates there and are scattered
// back (distinct PCs: no two lanes store to one place). max(w_min, w + dw) is
// std::max(w + dw, w_min) to the bit, signed zeros and NaN included.
PURKINJE_AVX512 void depress_rows(float* weights, std::size_t row_stride, const LtdRow* rows, std::size_t n_rows,
                                  const std::uint32_t* pcs, std::size_t n, const float* dws, float w_min,
                                  float* scratch, std::size_t scratch_size) noexcept {
  if (n > 32 || pcs[n - 1] - pcs[0] + 1 == n) {
    portable_kernels().depress_rows(weights, row_stride, rows, n_rows, pcs, n, dws, w_min, scratch, scratch_size);
    return;
  }
  const __mmask16 m0 = tail_mask16(n), m1 = n > 16 ? tail_mask16(n - 16) : static_cast<__mmask16>(0);
  const __m512i i0 = _mm512_maskz_loadu_epi32(m0, pcs), i1 = _mm512_maskz_loadu_epi32(m1, pcs + 16);
  const __m512 floor = _mm512_set1_ps(w_min);
  for (std::size_t c = 0; c < n_rows; ++c) {
    float* const row = weights + static_cast<std::size_t>(rows[c].gc) * row_stride;
    __m512 w0 = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m0, i0, row, 4);
    __m512 w1 = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m1, i1, row, 4);
    const float* dw = dws + rows[c].first_dw;
    for (std::uint32_t a = 0; a < rows[c].n_dws; ++a) {
      const __m512 d = _mm512_set1_ps(dw[a]);
      w0 = _mm512_max_ps(floor, _mm512_add_ps(w0, d));
      w1 = _mm512_max_ps(floor, _mm512_add_ps(w1, d));
    }
    _mm512_mask_i32scatter_ps(row, m0, i0, w0, 4);
    _mm512_mask_i32scatter_ps(row, m1, i1, w1, 4);
  }
}

// exp(x) = 2^k 2^(j/16) e^r: x 16/ln2 rounds to n = 16 k + j, r = x - n ln2/16 (Cody-Waite,
// |r| <= ln2/32), 2^(j/16) from a 16-entry table held in two registers (a permute, no
// gather), e^r - 1 by Taylor to r^7 (remainder < 2e-18), the table value times (1 + that) in
// one fused step, then 2^k. Within 1 ulp of std::exp (test_vector_kernels.cpp).
PURKINJE_AVX512 inline __m512d exp_pd(__m512d x) noexcept {
  x = _mm512_min_pd(_mm512_max_pd(x, _mm512_set1_pd(-700.0)), _mm512_set1_pd(700.0));
  const __m512d shift = _mm512_set1_pd(0x1.8p52);  // adding it rounds to an integer held in the low bits
  const __m512d t = _mm512_fmadd_pd(x, _mm512_set1_pd(16.0 / 0.693147180559945309417), shift);
  const __m512d n = _mm512_sub_pd(t, shift);
  __m512d r = _mm512_fnmadd_pd(n, _mm512_set1_pd(6.93147180369123816490e-01 / 16.0), x);
  r = _mm512_fnmadd_pd(n, _mm512_set1_pd(1.90821492927058770002e-10 / 16.0), r);
  const __m512d first = _mm512_setr_pd(0x1p+0, 0x1.0b5586cf9890fp+0, 0x1.172b83c7d517bp+0, 0x1.2387a6e756238p+0,
                                     0x1.306fe0a31b715p+0, 0x1.3dea64c123422p+0, 0x1.4bfdad5362a27p+0,
                                     0x1.5ab07dd485429p+0);
  const __m512d second = _mm512_setr_pd(0x1.6a09e667f3bcdp+0, 0x1.7a11473eb0187p+0, 0x1.8ace5422aa0dbp+0,
                                      0x1.9c49182a3f09p+0, 0x1.ae89f995ad3adp+0, 0x1.c199bdd85529cp+0,
                                      0x1.d5818dcfba487p+0, 0x1.ea4afa2a490dap+0);
  const __m512d table = _mm512_permutex2var_pd(first, _mm512_castpd_si512(t), second);  // index: the low 4 bits of n
  // Estrin's scheme: the PC and DCN loops wait on this chain, so it is kept short.
  const __m512d r2 = _mm512_mul_pd(r, r), r4 = _mm512_mul_pd(r2, r2);
  const __m512d p01 = _mm512_fmadd_pd(r, _mm512_set1_pd(0.5), _mm512_set1_pd(1.0));
  const __m512d p23 = _mm512_fmadd_pd(r, _mm512_set1_pd(1.0 / 24.0), _mm512_set1_pd(1.0 / 6.0));
  const __m512d p45 = _mm512_fmadd_pd(r, _mm512_set1_pd(1.0 / 720.0), _mm512_set1_pd(1.0 / 120.0));
  const __m512d low = _mm512_fmadd_pd(r2, p23, p01), high = _mm512_fmadd_pd(r2, _mm512_set1_pd(1.0 / 5040.0), p45);
  const __m512d q = _mm512_mul_pd(_mm512_fmadd_pd(r4, high, low), r);  // e^r - 1
  // 2^k into the exponent field: |x| <= 700 keeps the result normal.
  const __m512i k = _mm512_srai_epi64(_mm512_sub_epi64(_mm512_castpd_si512(t), _mm512_castpd_si512(shift)), 4);
  return _mm512_castsi512_pd(
      _mm512_add_epi64(_mm512_castpd_si512(_mm512_fmadd_pd(table, q, table)), _mm512_slli_epi64(k, 52)));
}

// g < 1e-200 nS is zero (as flush_tiny in the portable loop: no subnormal arithmetic).
PURKINJE_AVX512 inline __m512d flush_tiny(__m512d g) noexcept {
  return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(g, _mm512_set1_pd(1e-200), _CMP_LT_OQ), g, _mm512_setzero_pd());
}

struct CellConstants {
  __m512d am, ad, nm, nd, gm, gd, gl, gl_el, el, e_exc, e_inh, vthr, minus_dt_over_c, held_substeps;
};

PURKINJE_AVX512 CellConstants constants_of(const LifStepper& cell) noexcept {
  const LifParams& p = cell.p;
  return {_mm512_set1_pd(cell.ampa.mean), _mm512_set1_pd(cell.ampa.decay), _mm512_set1_pd(cell.nmda.mean),
          _mm512_set1_pd(cell.nmda.decay), _mm512_set1_pd(cell.gaba.mean), _mm512_set1_pd(cell.gaba.decay),
          _mm512_set1_pd(p.gl_ns), _mm512_set1_pd(p.gl_ns * p.el_mv), _mm512_set1_pd(p.el_mv),
          _mm512_set1_pd(p.e_exc_mv), _mm512_set1_pd(p.e_inh_mv), _mm512_set1_pd(p.vthr_mv),
          _mm512_set1_pd(-cell.dt_ms / p.c_pf), _mm512_set1_pd(static_cast<double>(cell.refractory_substeps))};
}

// The membrane step shared by both cell types, as the portable advance_cells: the new
// potential and refractory count, and the mask of the cells that fired.
PURKINJE_AVX512 inline __mmask8 finish_cells(const CellConstants& c, __mmask8 m, double* v, double* refractory,
                                             __m512d v_old, __m512d v_inf, __m512d g_total) noexcept {
  const __m512d v_new = _mm512_fmadd_pd(_mm512_sub_pd(v_old, v_inf), exp_pd(_mm512_mul_pd(c.minus_dt_over_c, g_total)), v_inf);
  const __m512d r_old = _mm512_maskz_loadu_pd(m, refractory);
  const __mmask8 held = _mm512_cmp_pd_mask(r_old, _mm512_setzero_pd(), _CMP_GT_OQ);
  const __mmask8 fire = _mm512_mask_cmp_pd_mask(static_cast<__mmask8>(m & ~held), v_new, c.vthr, _CMP_GE_OQ);
  _mm512_mask_storeu_pd(v, m, _mm512_mask_blend_pd(static_cast<__mmask8>(held | fire), v_new, c.el));
  __m512d r_new = _mm512_mask_sub_pd(r_old, held, r_old, _mm512_set1_pd(1.0));
  r_new = _mm512_mask_mov_pd(r_new, fire, c.held_substeps);
  _mm512_mask_storeu_pd(refractory, m, r_new);
  return fire;
}

PURKINJE_AVX512 std::size_t advance_purkinje_cells(const LifStepper& cell, std::size_t n, double* v, double* ampa,
                                                   double* refractory, std::uint32_t* fired, double*) noexcept {
  const CellConstants c = constants_of(cell);
  std::size_t n_fired = 0;
  for (std::size_t i = 0; i < n; i += 8) {
    const __mmask8 m = tail_mask8(n - i);
    const __m512d a = _mm512_maskz_loadu_pd(m, ampa + i);
    const __m512d ga = _mm512_mul_pd(a, c.am);
    const __m512d g_total = _mm512_add_pd(c.gl, ga);
    const __m512d v_inf = _mm512_div_pd(_mm512_fmadd_pd(ga, c.e_exc, c.gl_el), g_total);
    _mm512_mask_storeu_pd(ampa + i, m, flush_tiny(_mm512_mul_pd(a, c.ad)));
    const __m512d v_old = _mm512_maskz_loadu_pd(m, v + i);
    const __mmask8 fire = finish_cells(c, m, v + i, refractory + i, v_old, v_inf, g_total);
    if (fire != 0) n_fired += append_set_bits(fire, i, fired + n_fired);
  }
  return n_fired;
}

// With NMDA block 1/B, one reciprocal r = 1/(B D), D = B g_total, gives both 1/B = D r and
// 1/g_total = B^2 r (as the portable loop).
PURKINJE_AVX512 std::uint32_t advance_dcn_cells(const LifStepper& cell, double shared_ampa_mean_ns, std::size_t n,
                                                double* v, double* ampa, double* nmda, double* gaba,
                                                double* refractory, std::uint8_t* counts, double*) noexcept {
  const CellConstants c = constants_of(cell);
  const __m512d shared = _mm512_set1_pd(shared_ampa_mean_ns), one = _mm512_set1_pd(1.0);
  const __m512d block_scale = _mm512_set1_pd(1.2 / 3.57), minus_block_slope = _mm512_set1_pd(-0.062);
  std::uint32_t total = 0;
  for (std::size_t i = 0; i < n; i += 8) {
    const __mmask8 m = tail_mask8(n - i);
    const __m512d a = _mm512_maskz_loadu_pd(m, ampa + i), nm = _mm512_maskz_loadu_pd(m, nmda + i);
    const __m512d gb = _mm512_maskz_loadu_pd(m, gaba + i), v_old = _mm512_maskz_loadu_pd(m, v + i);
    const __m512d ga = _mm512_fmadd_pd(a, c.am, shared);
    const __m512d block_inv = _mm512_fmadd_pd(exp_pd(_mm512_mul_pd(minus_block_slope, v_old)), block_scale, one);
    const __m512d n_open = _mm512_maskz_mul_pd(_mm512_cmp_pd_mask(nm, _mm512_setzero_pd(), _CMP_GT_OQ), nm, c.nm);
    const __m512d gg = _mm512_mul_pd(gb, c.gm);
    const __m512d g_rest = _mm512_add_pd(_mm512_add_pd(c.gl, ga), gg);
    const __m512d d = _mm512_fmadd_pd(g_rest, block_inv, n_open);
    const __m512d r = _mm512_div_pd(one, _mm512_mul_pd(block_inv, d));
    const __m512d gn = _mm512_mul_pd(_mm512_mul_pd(n_open, d), r);
    const __m512d g_total = _mm512_add_pd(g_rest, gn);
    const __m512d num = _mm512_fmadd_pd(gg, c.e_inh, _mm512_fmadd_pd(_mm512_add_pd(ga, gn), c.e_exc, c.gl_el));
    const __m512d v_inf = _mm512_mul_pd(num, _mm512_mul_pd(_mm512_mul_pd(block_inv, block_inv), r));
    _mm512_mask_storeu_pd(nmda + i, m, flush_tiny(_mm512_mul_pd(nm, c.nd)));
    _mm512_mask_storeu_pd(gaba + i, m, flush_tiny(_mm512_mul_pd(gb, c.gd)));
    _mm512_mask_storeu_pd(ampa + i, m, flush_tiny(_mm512_mul_pd(a, c.ad)));
    const unsigned fire = finish_cells(c, m, v + i, refractory + i, v_old, v_inf, g_total);
    if (fire == 0) continue;
    total += static_cast<std::uint32_t>(__builtin_popcount(fire));
    for (unsigned f = fire; f != 0; f &= f - 1) ++counts[i + static_cast<unsigned>(__builtin_ctz(f))];
  }
  return total;
}

PURKINJE_AVX512 void exp_values(std::size_t n, const double* x, double* y) noexcept {
  for (std::size_t i = 0; i < n; i += 8) {
    const __mmask8 m = tail_mask8(n - i);
    _mm512_mask_storeu_pd(y + i, m, exp_pd(_mm512_maskz_loadu_pd(m, x + i)));
  }
}

}  // namespace

// The portable set with the loops AVX-512 does better (PF transmission GCC vectorises well).
const VectorKernels& avx512_kernels() noexcept {
  static const VectorKernels kernels = [] {
    VectorKernels k = portable_kernels();
    k.name = "avx512";
    k.tabulate_pairs = tabulate_pairs;
    k.advance_granule_classes = advance_granule_classes;
    k.any_row_left_its_group = any_row_left_its_group;
    k.relabel = relabel;
    k.depress_rows = depress_rows;
    k.advance_purkinje_cells = advance_purkinje_cells;
    k.advance_dcn_cells = advance_dcn_cells;
    k.exp = exp_values;
    return k;
  }();
  return kernels;
}

}  // namespace purkinje::cerebellar
