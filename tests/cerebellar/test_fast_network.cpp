// The fast network against the reference (cerebellar_network.hpp), side by side on the
// same input: identical spike trains, identical weights, GC potentials bit for bit, PC and
// DCN potentials within rounding (branchless_exp differs from std::exp by <= 2 ulp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "controller_fixture.hpp"
#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/cerebellar/cerebellar_network.hpp"
#include "purkinje/cerebellar/climbing_fibre_encoder.hpp"
#include "purkinje/cerebellar/fast_network.hpp"
#include "purkinje/cerebellar/mossy_fibre_encoder.hpp"
#include "purkinje/cerebellar/vector_kernels.hpp"
#include "purkinje/cerebellar/xoshiro.hpp"

namespace {

using namespace purkinje;
using namespace purkinje::cerebellar;

constexpr double kPi = 3.14159265358979323846;

// The circle task's kind of input: per joint a 2 s sine over its field range for the desired
// state, the actual state lagging it by 50 ms with noise, and the error this makes.
struct Drive {
  NetworkShape shape;
  MossyFibreEncoder mossy;
  ClimbingFibreEncoder climbing;
  Xoshiro256 noise{99};
  std::vector<std::uint32_t> mf, cf;
  std::vector<double> error;
  std::size_t n_cf = 0;

  explicit Drive(const NetworkShape& s)
      : shape(s),
        mossy(s, std::vector<JointFieldRanges>(s.joints, JointFieldRanges{{{-1, 1}, {-1, 1}, {-4, 4}, {-4, 4}}})),
        climbing(s, ClimbingFibreParams{}, 0.002, 1234), mf(4 * s.joints), cf(s.pc_count()), error(s.joints) {}

  // Before step `random_until`, every MF fires with probability 1/2 each step instead: many
  // distinct fibre traces, so many granule classes, which the circle's input then merges.
  long random_until = 0;
  std::vector<std::uint32_t> random_mf;

  void next(long step) {
    if (step < random_until) {
      random_mf.clear();
      for (std::uint32_t m = 0; m < shape.mf_count(); ++m)
        if (noise.uniform() < 0.5) random_mf.push_back(m);
    }
    const double t = 0.002 * static_cast<double>(step), lag = 0.05;
    JointVector qd{}, qa{}, vd{}, va{};
    for (std::size_t j = 0; j < shape.joints; ++j) {
      const double ph = static_cast<double>(j);
      qd[j] = std::sin(kPi * t + ph);
      vd[j] = kPi * std::cos(kPi * t + ph);
      const double jitter = 0.02 * (noise.uniform() - 0.5);
      qa[j] = 0.9 * std::sin(kPi * (t - lag) + ph) + jitter;
      va[j] = 0.9 * kPi * std::cos(kPi * (t - lag) + ph);
      error[j] = 0.02 * (qd[j] - qa[j]);
    }
    mossy.encode(qd, qa, vd, va, mf);
    n_cf = climbing.encode(error, cf);
  }
  std::span<const std::uint32_t> cfs() const { return {cf.data(), n_cf}; }
  std::span<const std::uint32_t> mfs(long step) const { return step < random_until ? random_mf : mf; }
};

double max_abs_diff(std::span<const double> a, std::span<const double> b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// Both engines side by side: every step the same GC spikes (cell and substep), PC and DCN
// counts and DCN spikes; at the end the same GC potentials and weights, bit for bit. PC and
// DCN potentials differ by rounding only (one reciprocal, SIMD): a potential of tens of mV
// resolves 1e-14 mV in double, so 1e-9 mV allows rounding and nothing else.
void expect_same_spike_trains(const NetworkShape& shape, long steps, const VectorKernels& kernels = best_kernels(),
                              long random_steps = 0) {
  CerebellarNetwork ref(shape, NetworkParams{});
  FastCerebellarNetwork fast(shape, NetworkParams{}, kernels);
  Drive drive(shape);
  drive.random_until = random_steps;
  double worst_pc = 0.0, worst_dcn = 0.0;
  std::size_t max_classes = 0;
  for (long n = 0; n < steps; ++n) {
    drive.next(n);
    ref.step(drive.mfs(n), drive.cfs());
    fast.step(drive.mfs(n), drive.cfs());
    const auto a = ref.last_gc_spikes(), b = fast.last_gc_spikes();
    ASSERT_EQ(a.size(), b.size()) << "step " << n;
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].gc, b[k].gc) << "step " << n;
      ASSERT_EQ(a[k].substep, b[k].substep) << "step " << n;
    }
    ASSERT_EQ(ref.last_step_spikes().pc, fast.last_step_spikes().pc) << "step " << n;
    ASSERT_EQ(ref.last_step_spikes().dcn, fast.last_step_spikes().dcn) << "step " << n;
    for (std::size_t i = 0; i < shape.pc_count(); ++i) ASSERT_EQ(ref.dcn_spikes()[i], fast.dcn_spikes()[i]);
    worst_pc = std::max(worst_pc, max_abs_diff(ref.pc_potentials_mv(), fast.pc_potentials_mv()));
    worst_dcn = std::max(worst_dcn, max_abs_diff(ref.dcn_potentials_mv(), fast.dcn_potentials_mv()));
    max_classes = std::max(max_classes, fast.granule_class_count());
  }
  for (std::size_t g = 0; g < shape.gc_count(); ++g) ASSERT_EQ(ref.gc_potential_mv(g), fast.gc_potential_mv(g));
  const auto wa = ref.weights(), wb = fast.weights();
  std::size_t differing = 0;
  for (std::size_t k = 0; k < wa.size(); ++k) differing += wa[k] != wb[k];
  EXPECT_EQ(differing, 0u);
  EXPECT_LT(worst_pc, 1e-9);
  EXPECT_LT(worst_dcn, 1e-9);
  // The run exercised every layer and the plasticity.
  const LayerSpikes& t = ref.total_spikes();
  EXPECT_GT(t.gc, 1000u);
  EXPECT_GT(t.cf, 100u);
  EXPECT_GT(t.pc, 1000u);
  EXPECT_GT(t.dcn, 1000u);
  EXPECT_GT(fast.granule_rekeyed_cells(), 0u);  // the fibres moved: classes split and merged
  std::printf("%s kernels, %ld steps: spikes gc %llu pc %llu dcn %llu cf %llu; max |dV| pc %.2e dcn %.2e mV; "
              "<= %zu GC classes of %zu cells; %llu cells re-keyed, %llu merges, %llu compactions\n",
              kernels.name, steps, static_cast<unsigned long long>(t.gc), static_cast<unsigned long long>(t.pc),
              static_cast<unsigned long long>(t.dcn), static_cast<unsigned long long>(t.cf), worst_pc, worst_dcn,
              max_classes, shape.gc_count(), static_cast<unsigned long long>(fast.granule_rekeyed_cells()),
              static_cast<unsigned long long>(fast.granule().merges()),
              static_cast<unsigned long long>(fast.granule().compactions()));
  EXPECT_GT(fast.granule().merges(), 0u);
  if (random_steps > 0) {  // the classes of random input gave way
    EXPECT_GT(fast.granule().compactions(), 0u);
    EXPECT_LT(fast.granule_class_count(), max_classes / 10);
  }
}

TEST(FastNetwork, SameSpikeTrainsAsTheReferenceForTenSecondsOfCircleInput) {
  expect_same_spike_trains(NetworkShape{6, 6, 10}, 5000);  // 7,776 GC, 120 PC: every layer, reduced
}

// The same with the portable loops, which a CPU without AVX-512 (and aarch64) runs.
TEST(FastNetwork, SameSpikeTrainsAsTheReferenceWithThePortableKernels) {
  if (&best_kernels() == &portable_kernels()) GTEST_SKIP() << "the test above ran the portable kernels";
  expect_same_spike_trains(NetworkShape{6, 6, 10}, 5000, portable_kernels());
}

// Random fibre input first (every cell its own class), then the circle's: the classes merge
// and the joints' slots are compacted, with each set of kernels.
TEST(FastNetwork, SameSpikeTrainsAsTheReferenceWhenRandomInputGivesWayToTheCircle) {
  expect_same_spike_trains(NetworkShape{6, 6, 10}, 2000, best_kernels(), 400);
  if (&best_kernels() != &portable_kernels()) expect_same_spike_trains(NetworkShape{6, 6, 10}, 2000, portable_kernels(), 400);
}

// The paper's sizes (10 fields per variable, 60,000 GC, 600 PC): the grouping of 100 pairs
// per side and the class table at full size, for 2 s (one circle).
TEST(FastNetwork, SameSpikeTrainsAsTheReferenceAtFullSizeForOneCircle) {
  expect_same_spike_trains(NetworkShape{}, 1000);
}

// LTD's other paths, each against the reference: a burst on every PC (depressed where the
// row lies), a burst on part of one micro-complex, PCs out of order and repeated (each
// repetition is one more update, as in the reference), a reset of the activity between
// them, a history ring small enough to overwrite arrivals still inside the window, and
// a depression strong enough to clip weights at their minimum.
void expect_same_weights_under_cf_bursts(const NetworkShape& shape, std::size_t history_capacity, double ltd_ns) {
  NetworkParams params;
  params.plasticity.ltd_history_capacity = history_capacity;
  params.plasticity.ltd_ns = ltd_ns;
  CerebellarNetwork ref(shape, params);
  FastCerebellarNetwork fast(shape, params);
  Drive drive(shape);
  std::vector<std::uint32_t> all(shape.pc_count()), part, repeated{7, 3, 3, 0, 11, 3, 0};
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
  for (std::uint32_t i = 5; i < 25; ++i) part.push_back(i);
  for (long n = 0; n < 1500; ++n) {
    drive.next(n);
    std::span<const std::uint32_t> cf = drive.cfs();
    if (n % 300 == 250) cf = all;
    if (n % 300 == 270) cf = part;
    if (n % 300 == 290) cf = repeated;
    if (n == 800) {
      ref.reset_activity();
      fast.reset_activity();
    }
    ref.step(drive.mf, cf);
    fast.step(drive.mf, cf);
    ASSERT_EQ(ref.last_step_spikes().gc, fast.last_step_spikes().gc) << "step " << n;
    ASSERT_EQ(ref.last_step_spikes().pc, fast.last_step_spikes().pc) << "step " << n;
    ASSERT_EQ(ref.last_step_spikes().dcn, fast.last_step_spikes().dcn) << "step " << n;
  }
  const auto wa = ref.weights(), wb = fast.weights();
  std::size_t differing = 0, at_min = 0;
  for (std::size_t k = 0; k < wa.size(); ++k) {
    differing += wa[k] != wb[k];
    at_min += wa[k] == static_cast<float>(params.weights.pf_pc_min_ns);
  }
  EXPECT_EQ(differing, 0u);
  // Each burst on every PC depresses all of them for each of the ~700 arrivals in the window.
  EXPECT_GT(fast.ltd_stats().updates, 5 * shape.pc_count() * (history_capacity < 700 ? 1 : 100));
  EXPECT_EQ(ref.ltd_history_overflows(), fast.ltd_history_overflows());
  std::printf("history of %zu, beta %g: %llu synapse updates, %zu of %zu weights at the minimum, %llu overflows\n",
              history_capacity, ltd_ns, static_cast<unsigned long long>(fast.ltd_stats().updates), at_min, wa.size(),
              static_cast<unsigned long long>(fast.ltd_history_overflows()));
}

TEST(FastNetwork, LtdOfBurstsAndRepeatedSpikesIsTheReferencesBitForBit) {
  expect_same_weights_under_cf_bursts(NetworkShape{2, 6, 10}, NetworkParams{}.plasticity.ltd_history_capacity, -0.001);
}

TEST(FastNetwork, LtdWithAnOverflowingHistoryAndClippedWeightsIsTheReferencesBitForBit) {
  // Hundreds of arrivals sit in a 400 ms window of this input: 64 slots overwrite most of them.
  // beta = -0.2 nS takes a weight from 1.6 nS to 0 within a burst's arrivals.
  expect_same_weights_under_cf_bursts(NetworkShape{2, 6, 10}, 64, -0.2);
}

// The controller with either engine: the same torques step for step.
TEST(FastNetwork, ControllerCommandsMatchTheReferenceEngine) {
  ControllerConfig fast_cfg = cerebellar::test::small_config(), ref_cfg = cerebellar::test::small_config();
  ref_cfg.params.set_text("engine", "reference");
  CerebellarController fast, ref;
  fast.configure(fast_cfg);
  ref.configure(ref_cfg);
  ASSERT_NE(fast.fast_network(), nullptr);
  ASSERT_NE(ref.reference_network(), nullptr);
  JointState state;
  state.dof = 7;
  JointReference desired;
  desired.dof = 7;
  JointCommand a, b;
  ASSERT_TRUE(fast.activate(state, a).is_ok());
  ASSERT_TRUE(ref.activate(state, b).is_ok());
  for (int n = 0; n < 2000; ++n) {
    cerebellar::test::sweep_envelope(fast_cfg, n, desired, state);
    UpdateInput in{0.002 * n, 0.002, &state, &desired};
    ASSERT_TRUE(fast.update(in, a).is_ok());
    ASSERT_TRUE(ref.update(in, b).is_ok());
    for (std::size_t j = 0; j < 7; ++j) ASSERT_EQ(a.torque_nm[j], b.torque_nm[j]) << "step " << n << " joint " << j;
  }
  EXPECT_GT(ref.network()->total_spikes().dcn, 0u);
  EXPECT_GT(ref.network()->total_spikes().cf, 0u);
}

TEST(FastNetwork, UnknownEngineIsAParameterErrorNamingTheField) {
  ControllerConfig c = cerebellar::test::small_config();
  c.params.set_text("engine", "gpu");
  CerebellarController ctl;
  try {
    ctl.configure(c);
    FAIL() << "configure accepted engine: gpu";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("engine: expected fast or reference, got 'gpu'"), std::string::npos) << e.what();
  }
}

}  // namespace
