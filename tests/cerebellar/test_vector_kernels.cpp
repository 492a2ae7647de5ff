// Each set of vector kernels (vector_kernels.hpp) against the portable one on the same
// input: the granule classes bit for bit, the PC and DCN cells with the same spikes,
// refractory counts and conductances and potentials within rounding, and their exp
// against std::exp. On a CPU without AVX-512 (or aarch64) the widest set is the portable one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "purkinje/cerebellar/network_params.hpp"
#include "purkinje/cerebellar/vector_kernels.hpp"
#include "purkinje/cerebellar/xoshiro.hpp"

namespace {

using namespace purkinje::cerebellar;

double between(Xoshiro256& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }

TEST(VectorKernels, ExpOfEachSetIsWithinTwoUlpOfStdExp) {
  // Finely where the network uses it (PC/DCN membrane factors: -dt G / C in [-50, 0]; the
  // NMDA block: -0.062 V in [-7, 7]), coarsely over the whole clamped range.
  std::vector<double> x, y;
  for (double v = -60.0; v <= 10.0; v += 1.0 / 4096.0 + 1e-9) x.push_back(v);
  for (double v = -700.0; v <= 700.0; v += 0.0137) x.push_back(v);
  x.push_back(0.0);
  y.resize(x.size());
  for (const VectorKernels* k : {&portable_kernels(), &best_kernels()}) {
    k->exp(x.size(), x.data(), y.data());
    double worst = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double ref = std::exp(x[i]);
      worst = std::max(worst, std::abs(y[i] - ref) / (std::nextafter(ref, 2 * ref) - ref));
    }
    EXPECT_LE(worst, 2.0) << k->name;
    EXPECT_EQ(y.back(), 1.0) << k->name;
    std::printf("%s exp: worst %.2f ulp from std::exp on [-700, 700]\n", k->name, worst);
  }
}

// Fibre means of 0-0.2 nS and membrane factors just below 1, for 6, 10 (the paper) and 20
// fields per variable (past the 16 one AVX-512 store holds).
TEST(VectorKernels, PairTablesOfEachSetAreThePortableOnesBitForBit) {
  for (std::size_t m : {6u, 10u, 20u}) {
    Xoshiro256 rng(m);
    std::vector<double> mean(4 * m), factor(4 * m);
    for (std::size_t k = 0; k < 4 * m; ++k) {
      mean[k] = rng.uniform() < 0.3 ? 0.0 : between(rng, 0.0, 0.2);
      factor[k] = mean[k] == 0.0 ? 1.0 : between(rng, 0.9, 1.0);
    }
    const double leak = 0.78;
    std::vector<float> ref(4 * m * m, -1.0f), got(4 * m * m, -1.0f);
    const std::size_t mm = m * m;
    portable_kernels().tabulate_pairs(m, leak, mean.data(), factor.data(), &ref[0], &ref[mm], &ref[2 * mm], &ref[3 * mm]);
    best_kernels().tabulate_pairs(m, leak, mean.data(), factor.data(), &got[0], &got[mm], &got[2 * mm], &got[3 * mm]);
    EXPECT_EQ(got, ref) << m << " fields";
    EXPECT_EQ(ref[mm + 1], static_cast<float>(leak * factor[0] * factor[m + 1]));  // f_ab of (a0, b1)
  }
}

// A joint's pair tables and 1,003 classes (a tail past 16) in the states the network holds:
// conductances of 0-4 active fibres of 0.18 nS, potentials around the -65..-40 mV span,
// refractory counts 0-2. 100 pairs (the paper's 10 fields: tables in registers) and 400
// (20 fields: tables in memory).
void expect_same_granule_classes(std::size_t pairs) {
  Xoshiro256 rng(7 + pairs);
  const std::size_t n = 1003;
  std::vector<float> g_ab(pairs), f_ab(pairs), g_cd(pairs), f_cd(pairs);
  for (std::size_t k = 0; k < pairs; ++k) {
    g_ab[k] = static_cast<float>(between(rng, 0.0, 0.36));
    g_cd[k] = static_cast<float>(between(rng, 0.0, 0.36));
    f_ab[k] = static_cast<float>(between(rng, 0.7, 0.9));
    f_cd[k] = static_cast<float>(between(rng, 0.9, 1.0));
  }
  const LifParams p = NetworkParams{}.granule;
  GranuleStep step;
  step.g_ab = g_ab.data();
  step.f_ab = f_ab.data();
  step.g_cd = g_cd.data();
  step.f_cd = f_cd.data();
  step.pairs = pairs;
  step.set_cell(p);
  std::vector<float> v(n);
  std::vector<std::int32_t> r(n);
  std::vector<std::uint32_t> ab(n), cd(n);
  for (std::size_t i = 0; i < n; ++i) {
    v[i] = static_cast<float>(between(rng, -66.0, -38.0));
    r[i] = static_cast<std::int32_t>(rng.next() % 3);
    ab[i] = static_cast<std::uint32_t>(rng.next() % pairs);
    cd[i] = static_cast<std::uint32_t>(rng.next() % pairs);
  }
  std::vector<float> v_ref = v;
  std::vector<std::int32_t> r_ref = r;
  std::vector<std::uint32_t> fired_ref(n), fired(n);
  const std::size_t n_ref =
      portable_kernels().advance_granule_classes(step, n, v_ref.data(), r_ref.data(), ab.data(), cd.data(),
                                                 fired_ref.data());
  const std::size_t n_fired =
      best_kernels().advance_granule_classes(step, n, v.data(), r.data(), ab.data(), cd.data(), fired.data());
  ASSERT_EQ(n_fired, n_ref);
  EXPECT_GT(n_ref, 10u);  // both sides of threshold were met
  EXPECT_LT(n_ref, n / 2);
  for (std::size_t k = 0; k < n_ref; ++k) ASSERT_EQ(fired[k], fired_ref[k]);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(v[i], v_ref[i]) << "class " << i;
    ASSERT_EQ(r[i], r_ref[i]) << "class " << i;
  }
}

TEST(VectorKernels, GranuleClassesOfEachSetAreThePortableOnesBitForBit) {
  expect_same_granule_classes(100);
  expect_same_granule_classes(400);
}

// The group check: rows equal to their group's first row, then one value of one row off by
// one ulp, for tables in registers (100 rows) and in memory (400).
TEST(VectorKernels, GroupCheckOfEachSetFindsTheOneRowThatLeft) {
  for (std::size_t n : {100u, 400u}) {
    Xoshiro256 rng(n);
    std::vector<float> g(n), f(n);
    std::vector<std::uint32_t> first(n);
    for (std::size_t k = 0; k < n; ++k) {
      first[k] = static_cast<std::uint32_t>(k < 7 ? k : rng.next() % 7);  // 7 groups led by rows 0-6
      g[k] = g[first[k]] = static_cast<float>(first[k] == k ? rng.uniform() : g[first[k]]);
      f[k] = f[first[k]] = static_cast<float>(first[k] == k ? rng.uniform() : f[first[k]]);
    }
    for (const VectorKernels* kernels : {&portable_kernels(), &best_kernels()}) {
      EXPECT_FALSE(kernels->any_row_left_its_group(n, g.data(), f.data(), first.data())) << kernels->name << " " << n;
      for (std::size_t row : {std::size_t{9}, n - 1}) {
        for (std::vector<float>* values : {&g, &f}) {
          const float kept = (*values)[row];
          (*values)[row] = std::nextafter(kept, 2.0f);
          EXPECT_TRUE(kernels->any_row_left_its_group(n, g.data(), f.data(), first.data()))
              << kernels->name << " " << n << " row " << row;
          (*values)[row] = kept;
        }
      }
    }
  }
}

TEST(VectorKernels, RelabelOfEachSetRenamesEveryCell) {
  for (std::size_t slots : {100u, 300u}) {
    Xoshiro256 rng(slots);
    const std::uint32_t first = 5000;
    std::vector<std::uint32_t> to(slots), cells(10003), expected(cells.size());
    for (std::size_t c = 0; c < slots; ++c) to[c] = first + static_cast<std::uint32_t>(rng.next() % slots);
    for (std::size_t k = 0; k < cells.size(); ++k) {
      cells[k] = first + static_cast<std::uint32_t>(rng.next() % slots);
      expected[k] = to[cells[k] - first];
    }
    best_kernels().relabel(cells.size(), cells.data(), to.data(), first, slots);
    EXPECT_EQ(cells, expected) << slots << " slots";
  }
}

// A PF spike's row of 603 weights (a tail past 16), some near the maximum so the clip acts,
// onto the PCs' conductances: the same bits from each set, learning on and off.
TEST(VectorKernels, ParallelFibreTransmissionOfEachSetIsThePortableOneBitForBit) {
  Xoshiro256 rng(5);
  const std::size_t n = 603;
  std::vector<float> w(n);
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) {
    w[i] = static_cast<float>(i % 7 == 0 ? between(rng, 4.999, 5.0) : between(rng, 0.0, 5.0));
    g[i] = between(rng, 0.0, 30.0);
  }
  for (bool learning : {true, false}) {
    std::vector<float> w_ref = w, w_got = w;
    std::vector<double> g_ref = g, g_got = g;
    portable_kernels().transmit_parallel_fibre(n, w_ref.data(), g_ref.data(), 0.002f, 5.0f, learning);
    best_kernels().transmit_parallel_fibre(n, w_got.data(), g_got.data(), 0.002f, 5.0f, learning);
    EXPECT_EQ(w_got, w_ref) << "learning " << learning;
    EXPECT_EQ(g_got, g_ref) << "learning " << learning;
    EXPECT_EQ(w_ref == w, !learning);
    EXPECT_EQ(w_ref[0], learning ? std::min(w[0] + 0.002f, 5.0f) : w[0]);
    EXPECT_EQ(g_ref[1], g[1] + w[1]);
  }
}

// LTD on 40 rows of 600 synapses: 7, 23 (a step's usual), 32 and 45 spiking PCs spread over
// the row, and 100 in one range (a micro-complex's burst); chains of 1-12 arrivals, some
// strong enough to clip at w_min. Each set against the reference's loop, bit for bit.
TEST(VectorKernels, LtdOfEachSetIsTheReferencesLoopBitForBit) {
  const std::size_t stride = 600, n_rows = 40;
  for (std::size_t n : {7u, 23u, 32u, 45u, 100u}) {
    Xoshiro256 rng(n);
    std::vector<std::uint32_t> pcs;
    if (n == 100) {
      for (std::uint32_t i = 0; i < n; ++i) pcs.push_back(200 + i);
    } else {
      for (std::uint32_t i = 0; i < stride && pcs.size() < n; ++i)
        if (rng.uniform() < 1.3 * static_cast<double>(n) / stride) pcs.push_back(i);
    }
    ASSERT_EQ(pcs.size(), n);
    std::vector<LtdRow> rows(n_rows);
    std::vector<float> dws, w(stride * 100), scratch(512);
    for (std::size_t r = 0; r < n_rows; ++r) {
      rows[r] = {static_cast<std::uint32_t>(2 * r + 1), static_cast<std::uint32_t>(dws.size()),
                 static_cast<std::uint32_t>(1 + rng.next() % 12)};
      for (std::uint32_t a = 0; a < rows[r].n_dws; ++a)
        dws.push_back(-static_cast<float>(r % 5 == 0 ? between(rng, 0.1, 0.5) : between(rng, 0.0, 0.002)));
    }
    for (float& x : w) x = static_cast<float>(between(rng, 0.0, 2.0));
    std::vector<float> expected = w;
    for (const LtdRow& r : rows)
      for (std::uint32_t a = 0; a < r.n_dws; ++a)
        for (std::uint32_t pc : pcs) {
          float& x = expected[r.gc * stride + pc];
          x = std::max(x + dws[r.first_dw + a], 0.0f);
        }
    for (const VectorKernels* kernels : {&portable_kernels(), &best_kernels()}) {
      std::vector<float> got = w;
      kernels->depress_rows(got.data(), stride, rows.data(), n_rows, pcs.data(), n, dws.data(), 0.0f, scratch.data(),
                            scratch.size());
      EXPECT_EQ(got, expected) << kernels->name << ", " << n << " PCs";
    }
    EXPECT_GT(std::count(expected.begin(), expected.end(), 0.0f), 0) << "some weights were clipped";
  }
}

struct CellArrays {
  std::vector<double> v, ampa, nmda, gaba, refractory;
  explicit CellArrays(std::size_t n) : v(n), ampa(n), nmda(n), gaba(n), refractory(n) {}
};

// Cells in the states the network drives them through: potentials from below rest to past
// threshold, conductances from zero to the bursts of PF and CF input, some refractory.
CellArrays random_cells(std::size_t n, std::uint64_t seed) {
  Xoshiro256 rng(seed);
  CellArrays c(n);
  for (std::size_t i = 0; i < n; ++i) {
    c.v[i] = between(rng, -75.0, -45.0);
    c.ampa[i] = rng.uniform() < 0.2 ? 0.0 : between(rng, 0.0, 40.0);
    c.nmda[i] = rng.uniform() < 0.5 ? 0.0 : between(rng, 0.0, 2.0);
    c.gaba[i] = between(rng, 0.0, 3.0);
    c.refractory[i] = static_cast<double>(rng.next() % 4 == 0 ? 1 + rng.next() % 2 : 0);
  }
  return c;
}

void expect_within_rounding(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_NEAR(a[i], b[i], 1e-12 * (1.0 + std::abs(b[i]))) << what << " of cell " << i;
}

TEST(VectorKernels, PurkinjeAndDcnCellsOfEachSetSpikeAsThePortableOnes) {
  const NetworkParams params;
  const LifStepper purkinje(params.purkinje, params.substep_ms), dcn(params.dcn, params.substep_ms);
  const std::size_t n = 1003;
  std::vector<double> scratch(n);
  {
    CellArrays ref = random_cells(n, 11), got = ref;
    std::vector<std::uint32_t> fired_ref(n), fired(n);
    const std::size_t n_ref = portable_kernels().advance_purkinje_cells(purkinje, n, ref.v.data(), ref.ampa.data(),
                                                                        ref.refractory.data(), fired_ref.data(),
                                                                        scratch.data());
    const std::size_t n_got = best_kernels().advance_purkinje_cells(purkinje, n, got.v.data(), got.ampa.data(),
                                                                    got.refractory.data(), fired.data(), scratch.data());
    ASSERT_EQ(n_got, n_ref);
    EXPECT_GT(n_ref, 10u);
    for (std::size_t k = 0; k < n_ref; ++k) ASSERT_EQ(fired[k], fired_ref[k]);
    EXPECT_EQ(got.ampa, ref.ampa);
    EXPECT_EQ(got.refractory, ref.refractory);
    expect_within_rounding(got.v, ref.v, "PC potential");
  }
  {
    CellArrays ref = random_cells(n, 12), got = ref;
    std::vector<std::uint8_t> counts_ref(n, 0), counts(n, 0);
    const double shared_ampa_ns = 1.5;
    const std::uint32_t n_ref = portable_kernels().advance_dcn_cells(
        dcn, shared_ampa_ns, n, ref.v.data(), ref.ampa.data(), ref.nmda.data(), ref.gaba.data(),
        ref.refractory.data(), counts_ref.data(), scratch.data());
    const std::uint32_t n_got = best_kernels().advance_dcn_cells(dcn, shared_ampa_ns, n, got.v.data(),
                                                                 got.ampa.data(), got.nmda.data(), got.gaba.data(),
                                                                 got.refractory.data(), counts.data(), scratch.data());
    ASSERT_EQ(n_got, n_ref);
    EXPECT_GT(n_ref, 10u);
    EXPECT_EQ(counts, counts_ref);
    EXPECT_EQ(got.ampa, ref.ampa);
    EXPECT_EQ(got.nmda, ref.nmda);
    EXPECT_EQ(got.gaba, ref.gaba);
    EXPECT_EQ(got.refractory, ref.refractory);
    expect_within_rounding(got.v, ref.v, "DCN potential");
  }
}

}  // namespace
