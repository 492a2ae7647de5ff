// The granular layer, the PF-PC plasticity and the LTD kernel on small networks.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "purkinje/cerebellar/cerebellar_network.hpp"
#include "purkinje/cerebellar/stdp_kernel.hpp"
#include "purkinje/types/error.hpp"

namespace {

using namespace purkinje::cerebellar;

TEST(LtdKernel, PeaksAtOneAtMinusTauAndVanishesFromMinusDk) {
  const double tau = 0.1, dk = 0.07;  // paper: tau_LTD = 100 ms, dk = 70 ms
  EXPECT_NEAR(ltd_kernel(-tau, tau, dk), 1.0, 1e-12);
  EXPECT_EQ(ltd_kernel(-dk, tau, dk), 0.0);
  EXPECT_EQ(ltd_kernel(0.0, tau, dk), 0.0);
  EXPECT_EQ(ltd_kernel(+0.05, tau, dk), 0.0);
  for (double x = -0.4; x < -dk; x += 0.001) EXPECT_LE(ltd_kernel(x, tau, dk), 1.0 + 1e-12);
  // Eq. 17 at x = -130 ms: u = -2, k = 2 e^{-1}.
  EXPECT_NEAR(ltd_kernel(-0.13, tau, dk), 2.0 * std::exp(-1.0), 1e-12);
  // The paper: near zero past -tau - 10 (tau - dk): u = -11, k = 11 e^{-10}.
  EXPECT_NEAR(ltd_kernel(-0.4, tau, dk), 11.0 * std::exp(-10.0), 1e-12);
}

// One joint, the paper's 10 fields per variable, 1 + 1 PC.
NetworkShape one_joint() { return {1, 10, 1}; }

TEST(GranuleLayer, OnlyTheCellOfTheFourActiveFibresFires) {
  const NetworkShape shape = one_joint();
  CerebellarNetwork net(shape, NetworkParams{});
  const std::uint32_t a = 3, b = 7, c = 0, d = 9;  // one field per subgroup
  const std::vector<std::uint32_t> mf = {a, 10 + b, 20 + c, 30 + d};
  const std::uint32_t expected_gc = ((a * 10 + b) * 10 + c) * 10 + d;
  std::map<std::uint32_t, int> fired;
  const int steps = 500;  // 1 s
  for (int n = 0; n < steps; ++n) {
    net.step(mf, {});
    for (const GcSpike& s : net.last_gc_spikes()) ++fired[s.gc];
  }
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired.begin()->first, expected_gc);
  const double rate_hz = fired.begin()->second / (steps * 0.002);
  // Driven by a 500 Hz volley of 4 x 0.18 nS and needing two volleys to reach threshold
  // from rest, the cell fires on every other volley: 250 Hz (the authors' EDLUT: ~280 Hz).
  EXPECT_NEAR(rate_hz, 250.0, 2.0);
  std::printf("active GC: %.1f Hz, %.2f GC spikes per step over 6 joints\n", rate_hz, 6 * rate_hz * 0.002);
  RecordProperty("gc_rate_hz", std::to_string(rate_hz));
}

TEST(GranuleLayer, ThreeOfFourFibresNeverFire) {
  CerebellarNetwork net(one_joint(), NetworkParams{});
  const std::vector<std::uint32_t> mf = {1, 12, 23};  // the fourth subgroup silent
  for (int n = 0; n < 500; ++n) net.step(mf, {});
  EXPECT_EQ(net.total_spikes().gc, 0u);
}

// Smallest network: 1 joint, 1 field per variable (so 1 GC), 1 agonist + 1 antagonist PC.
struct Tiny {
  NetworkShape shape{1, 1, 1};
  NetworkParams params;
  std::vector<std::uint32_t> all_mf{0, 1, 2, 3};
};

TEST(Plasticity, LtpAddsAlphaPerParallelFibreSpikeToEverySynapseOfItsRow) {
  Tiny t;
  CerebellarNetwork net(t.shape, t.params);
  std::int64_t emitted = 0;
  for (int n = 0; n < 100; ++n) {
    net.step(t.all_mf, {});
    emitted += static_cast<std::int64_t>(net.last_gc_spikes().size());
  }
  // A spike emitted at substep s arrives at s + 1 + delay: arrivals up to the last substep.
  const std::int64_t delay = 2, last = net.substeps_done() - 1;
  std::int64_t arrived = 0;
  CerebellarNetwork replay(t.shape, t.params);
  for (int n = 0; n < 100; ++n) {
    replay.step(t.all_mf, {});
    for (const GcSpike& s : replay.last_gc_spikes()) arrived += s.substep + 1 + delay <= last;
  }
  ASSERT_GT(emitted, 10);
  for (std::size_t pc = 0; pc < 2; ++pc)
    EXPECT_NEAR(net.weight(0, pc), 1.6 + 0.002 * static_cast<double>(arrived), 1e-4);
}

TEST(Plasticity, LtdOnAClimbingFibreSpikeSumsTheKernelOverEarlierParallelFibreSpikes) {
  Tiny t;
  t.params.plasticity.ltp_ns = 0.0;  // isolate LTD
  CerebellarNetwork net(t.shape, t.params);
  std::vector<std::int64_t> pf_arrivals;
  const int cf_step = 200;  // 400 ms in: the history covers the whole kernel
  const std::vector<std::uint32_t> cf_agonist = {0};
  for (int n = 0; n <= cf_step + 2; ++n) {
    net.step(t.all_mf, n == cf_step ? std::span<const std::uint32_t>(cf_agonist) : std::span<const std::uint32_t>());
    for (const GcSpike& s : net.last_gc_spikes()) pf_arrivals.push_back(s.substep + 1 + 2);
  }
  // The CF spike enters at the step's start (substep 4 n) and arrives 1 ms = 2 substeps later.
  const std::int64_t cf_arrival = 4 * cf_step + 2;
  double sum = 0.0;
  for (std::int64_t pf : pf_arrivals)
    if (pf <= cf_arrival) sum += ltd_kernel((pf - cf_arrival) * 0.5e-3, 0.1, 0.07);
  ASSERT_GT(sum, 1.0);
  EXPECT_NEAR(net.weight(0, 0), 1.6 - 0.001 * sum, 1e-4);
  EXPECT_FLOAT_EQ(net.weight(0, 1), 1.6f);  // the antagonist PC got no CF spike
}

TEST(Plasticity, WeightsStayInsideTheirRange) {
  Tiny t;
  t.params.plasticity.ltp_ns = 1.0;
  CerebellarNetwork up(t.shape, t.params);
  for (int n = 0; n < 50; ++n) up.step(t.all_mf, {});
  EXPECT_FLOAT_EQ(up.weight(0, 0), 5.0f);
  t.params.plasticity.ltp_ns = 0.0;
  t.params.plasticity.ltd_ns = -10.0;
  CerebellarNetwork down(t.shape, t.params);
  const std::vector<std::uint32_t> cf = {0};
  for (int n = 0; n < 200; ++n) down.step(t.all_mf, n > 100 ? std::span<const std::uint32_t>(cf) : std::span<const std::uint32_t>());
  EXPECT_FLOAT_EQ(down.weight(0, 0), 0.0f);
}

TEST(Plasticity, FrozenWhenLearningIsOff) {
  Tiny t;
  t.params.plasticity.learning = false;
  CerebellarNetwork net(t.shape, t.params);
  const std::vector<std::uint32_t> cf = {0, 1};
  for (int n = 0; n < 300; ++n) net.step(t.all_mf, cf);
  EXPECT_GT(net.total_spikes().gc, 0u);
  EXPECT_FLOAT_EQ(net.weight(0, 0), 1.6f);
  EXPECT_FLOAT_EQ(net.weight(0, 1), 1.6f);
}

TEST(Plasticity, HistoryOverflowIsCountedNotAllocated) {
  Tiny t;
  t.params.plasticity.ltd_history_capacity = 4;
  CerebellarNetwork net(t.shape, t.params);
  for (int n = 0; n < 100; ++n) net.step(t.all_mf, {});
  EXPECT_GT(net.ltd_history_overflows(), 0u);
}

TEST(Network, CountsSpikesPerLayer) {
  Tiny t;
  CerebellarNetwork net(t.shape, t.params);
  const std::vector<std::uint32_t> cf = {1};
  net.step(t.all_mf, cf);
  EXPECT_EQ(net.last_step_spikes().mf, 4u);
  EXPECT_EQ(net.last_step_spikes().cf, 1u);
  for (int n = 0; n < 99; ++n) net.step(t.all_mf, {});
  EXPECT_EQ(net.total_spikes().mf, 400u);
  EXPECT_EQ(net.total_spikes().cf, 1u);
  EXPECT_GT(net.total_spikes().gc, 0u);
  std::uint64_t dcn = 0;
  for (std::uint8_t s : net.dcn_spikes()) dcn += s;
  EXPECT_EQ(dcn, net.last_step_spikes().dcn);
}

TEST(Network, RejectsADelayThatIsNotWholeSubsteps) {
  NetworkParams p;
  p.synaptic_delay_ms = 0.7;
  EXPECT_THROW(CerebellarNetwork(NetworkShape{1, 1, 1}, p), purkinje::ParameterError);
}

}  // namespace
