// The fast network against the reference (cerebellar_network.hpp), side by side on the
// same input: identical spike trains, identical weights, GC potentials bit for bit, PC and
// DCN potentials within rounding (branchless_exp differs from std::exp by <= 2 ulp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "controller_fixture.hpp"
#include "purkinje/cerebellar/branchless_exp.hpp"
#include "purkinje/cerebellar/cerebellar_controller.hpp"
#include "purkinje/cerebellar/cerebellar_network.hpp"
#include "purkinje/cerebellar/climbing_fibre_encoder.hpp"
#include "purkinje/cerebellar/fast_network.hpp"
#include "purkinje/cerebellar/mossy_fibre_encoder.hpp"
#include "purkinje/cerebellar/xoshiro.hpp"

namespace {

using namespace purkinje;
using namespace purkinje::cerebellar;

constexpr double kPi = 3.14159265358979323846;

TEST(BranchlessExp, WithinTwoUlpOfStdExpOverTheRangeTheNetworkUses) {
  // PC/DCN membrane factors: -dt G / C in [-50, 0]; the NMDA block: -0.062 V in [-7, 7].
  double worst = 0.0;
  for (double x = -60.0; x <= 10.0; x += 1.0 / 4096.0 + 1e-9) {
    const double ref = std::exp(x), got = branchless_exp(x);
    worst = std::max(worst, std::abs(got - ref) / (std::nextafter(ref, 2 * ref) - ref));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(branchless_exp(0.0), 1.0);
  std::printf("branchless_exp: worst %.2f ulp from std::exp on [-60, 10]\n", worst);
}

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

  void next(long step) {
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
void expect_same_spike_trains(const NetworkShape& shape, long steps) {
  CerebellarNetwork ref(shape, NetworkParams{});
  FastCerebellarNetwork fast(shape, NetworkParams{});
  Drive drive(shape);
  double worst_pc = 0.0, worst_dcn = 0.0;
  std::size_t max_classes = 0;
  for (long n = 0; n < steps; ++n) {
    drive.next(n);
    ref.step(drive.mf, drive.cfs());
    fast.step(drive.mf, drive.cfs());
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
  EXPECT_EQ(fast.ltd_stats().deferred_updates, 0u);
  std::printf("%ld steps: spikes gc %llu pc %llu dcn %llu cf %llu; max |dV| pc %.2e dcn %.2e mV; "
              "<= %zu GC classes of %zu cells; %llu cells re-keyed\n",
              steps, static_cast<unsigned long long>(t.gc), static_cast<unsigned long long>(t.pc),
              static_cast<unsigned long long>(t.dcn), static_cast<unsigned long long>(t.cf), worst_pc, worst_dcn,
              max_classes, shape.gc_count(), static_cast<unsigned long long>(fast.granule_rekeyed_cells()));
}

TEST(FastNetwork, SameSpikeTrainsAsTheReferenceForTenSecondsOfCircleInput) {
  expect_same_spike_trains(NetworkShape{6, 6, 10}, 5000);  // 7,776 GC, 120 PC: every layer, reduced
}

// The paper's sizes (10 fields per variable, 60,000 GC, 600 PC): the grouping of 100 pairs
// per side and the class table at full size, for 2 s (one circle).
TEST(FastNetwork, SameSpikeTrainsAsTheReferenceAtFullSizeForOneCircle) {
  expect_same_spike_trains(NetworkShape{}, 1000);
}

// A CF burst on every PC with a budget of one PF arrival per step: the depression is spread
// over later steps, none is lost. With no PF arriving meanwhile (the fibres are silent), the
// weights end bit for bit where the reference, which applies it at once, puts them.
TEST(FastNetwork, LtdPastTheBudgetIsDeferredNotDropped) {
  const NetworkShape shape{1, 1, 2};  // one GC, 2 + 2 PCs
  CerebellarNetwork ref(shape, NetworkParams{});
  FastNetworkOptions options;
  options.ltd_budget_updates = shape.pc_count();  // one arrival x every PC per step
  FastCerebellarNetwork fast(shape, NetworkParams{}, options);
  const std::vector<std::uint32_t> all_mf{0, 1, 2, 3}, all_cf{0, 1, 2, 3};
  for (int n = 0; n < 100; ++n) {  // 200 ms of PF spikes at 250 Hz
    ref.step(all_mf, {});
    fast.step(all_mf, {});
  }
  for (int n = 0; n < 10; ++n) {  // the last spikes arrive
    ref.step({}, {});
    fast.step({}, {});
  }
  ref.step({}, all_cf);
  fast.step({}, all_cf);
  EXPECT_EQ(fast.ltd_step_updates(), shape.pc_count());
  for (int n = 0; n < 200; ++n) {
    ref.step({}, {});
    fast.step({}, {});
  }
  const auto& st = fast.ltd_stats();
  // Of the 50 PF spikes, the ~37 that arrived 70-400 ms before the CF are depressed.
  EXPECT_GT(st.deferred_updates, 30u * shape.pc_count());
  EXPECT_EQ(st.updates % shape.pc_count(), 0u);
  EXPECT_EQ(st.max_delay_steps + 1, st.updates / shape.pc_count());
  EXPECT_EQ(st.pending_jobs, 0u);
  for (std::size_t i = 0; i < shape.pc_count(); ++i) {
    EXPECT_EQ(ref.weight(0, i), fast.weight(0, i));
    EXPECT_LT(fast.weight(0, i), 1.6f + 50 * 0.002f);  // depressed below LTP alone
  }
  std::printf("burst on %zu PCs: %llu updates, %llu deferred, last one %llu steps late\n", shape.pc_count(),
              static_cast<unsigned long long>(st.updates), static_cast<unsigned long long>(st.deferred_updates),
              static_cast<unsigned long long>(st.max_delay_steps));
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
