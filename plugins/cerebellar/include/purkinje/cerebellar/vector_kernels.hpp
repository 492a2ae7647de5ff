// The fast engine's innermost loops, chosen once at configure for the CPU it runs on: a
// portable C++ version (any x86-64, aarch64; GCC vectorises it, and on x86-64 builds
// AVX-512, AVX2 and baseline clones of it) and, on x86-64 CPUs with AVX-512, one written with
// its intrinsics (gathers, masks and a table-driven exp that GCC does not emit from C++
// under its generic tuning). tests/cerebellar/test_vector_kernels.cpp holds them to each
// other: the granule classes bit for bit, PC and DCN within rounding and with the same spikes.
#pragma once

#include <cstddef>
#include <cstdint>

#include "purkinje/cerebellar/lif_neuron.hpp"

namespace purkinje::cerebellar {

// One substep of a joint's granule classes (granule_classes.hpp), in the reference's float
// expressions: the pair tables of the joint and the cell constants.
struct GranuleStep {
  const float *g_ab = nullptr, *f_ab = nullptr, *g_cd = nullptr, *f_cd = nullptr;
  std::size_t pairs = 0;  // entries of each table
  float gl = 0, gl_el = 0, e_exc = 0, el = 0, vthr = 0;
  // The cell's constants in the float the reference's granule update uses.
  void set_cell(const LifParams& p) noexcept {
    gl = static_cast<float>(p.gl_ns);
    gl_el = static_cast<float>(p.gl_ns * p.el_mv);
    e_exc = static_cast<float>(p.e_exc_mv);
    el = static_cast<float>(p.el_mv);
    vthr = static_cast<float>(p.vthr_mv);
  }
};

// One cell's share of a CF spike's LTD (ltd_history.hpp): its row and the kernel values of
// its arrivals in the window, newest first: dws[first_dw, first_dw + n_dws).
struct LtdRow {
  std::uint32_t gc = 0, first_dw = 0, n_dws = 0;
};

struct VectorKernels {
  const char* name = "portable";
  // The m x m pair values of one joint (granule_classes.hpp) from its 4 m fibres' substep
  // means and membrane factors, in the reference's expressions (adds and multiplies only).
  void (*tabulate_pairs)(std::size_t m, double leak, const double* mean, const double* factor, float* g_ab,
                         float* f_ab, float* g_cd, float* f_cd) noexcept = nullptr;
  // Advances classes [0, n) (potential v, refractory substeps r, pair indices ab and cd
  // into the tables); writes the indices of those at or above threshold to `fired`
  // (ascending) and returns their number. Their reset is the caller's.
  std::size_t (*advance_granule_classes)(const GranuleStep& step, std::size_t n, float* v, std::int32_t* r,
                                         const std::uint32_t* ab, const std::uint32_t* cd,
                                         std::uint32_t* fired) noexcept = nullptr;
  // True when some row k of n has a value (g[k], f[k]) that differs, bitwise, from that of
  // row first_row[k] (< n): a group of equal pair values split.
  bool (*any_row_left_its_group)(std::size_t n, const float* g, const float* f,
                                 const std::uint32_t* first_row) noexcept = nullptr;
  // cells[k] = to[cells[k] - first] for k < n (every cells[k] - first < slots).
  void (*relabel)(std::size_t n, std::uint32_t* cells, const std::uint32_t* to, std::uint32_t first,
                  std::size_t slots) noexcept = nullptr;
  // A PF spike on the n PCs: each takes the weight it finds (g[i] += w[i]), then, when
  // `learning`, the weight is potentiated (w[i] = min(w[i] + ltp, w_max)).
  void (*transmit_parallel_fibre)(std::size_t n, float* w, double* g, float ltp, float w_max,
                                  bool learning) noexcept = nullptr;
  // LTD: each row takes its updates on its synapses of the n spiking PCs (ascending, each
  // once), w = max(w + dw, w_min) in order, as the reference. `scratch`: 512 floats, or more
  // for n past 512.
  void (*depress_rows)(float* weights, std::size_t row_stride, const LtdRow* rows, std::size_t n_rows,
                       const std::uint32_t* pcs, std::size_t n, const float* dws, float w_min,
                       float* scratch, std::size_t scratch_size) noexcept = nullptr;
  // LifStepper::advance for n Purkinje cells (AMPA only; refractory substeps held as whole
  // doubles); writes the indices of the cells that fired to `fired` (ascending) and returns
  // their number. `scratch`: n doubles.
  std::size_t (*advance_purkinje_cells)(const LifStepper& cell, std::size_t n, double* v, double* ampa,
                                        double* refractory, std::uint32_t* fired, double* scratch) noexcept = nullptr;
  // The same for n DCN cells (AMPA with a trace shared by all, NMDA with its block, GABA);
  // adds each cell's spike to `counts` and returns how many fired.
  std::uint32_t (*advance_dcn_cells)(const LifStepper& cell, double shared_ampa_mean_ns, std::size_t n, double* v,
                                     double* ampa, double* nmda, double* gaba, double* refractory,
                                     std::uint8_t* counts, double* scratch) noexcept = nullptr;
  // The exp those two use, on n values: within 2 ulp of std::exp over [-700, 700].
  void (*exp)(std::size_t n, const double* x, double* y) noexcept = nullptr;
};

// The portable kernels.
const VectorKernels& portable_kernels() noexcept;
// The widest this CPU runs (the portable ones where nothing wider is built).
const VectorKernels& best_kernels() noexcept;

}  // namespace purkinje::cerebellar
