// One conductance LIF cell of each kind against RK4 at 1 us with the exact conductances.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "purkinje/cerebellar/lif_neuron.hpp"
#include "purkinje/cerebellar/network_params.hpp"

namespace {

using namespace purkinje::cerebellar;

// A synaptic volley: at `time_ms` every receptor jumps by its weight (nS).
struct Volley {
  double time_ms;
  double ampa_ns, nmda_ns, gaba_ns;
};

double dvdt(const LifParams& p, double v, double ga, double gn, double gg) {
  const double i = -p.gl_ns * (v - p.el_mv) - (ga + gn * nmda_block(v)) * (v - p.e_exc_mv) - gg * (v - p.e_inh_mv);
  return i / p.c_pf;
}

// RK4 at 1 us; conductances are exact exponentials between volleys. Returns spike times
// (linear interpolation of the crossing within the 1 us step) and V sampled every `dt_ms`.
struct Trace {
  std::vector<double> spikes_ms;
  std::vector<double> v_mv;
};

Trace reference(const LifParams& p, const std::vector<Volley>& volleys, double t_end_ms, double sample_ms) {
  const double h = 1e-3;
  const auto steps = static_cast<long>(std::lround(t_end_ms / h));
  const auto per_sample = static_cast<long>(std::lround(sample_ms / h));
  Trace out;
  double v = p.el_mv, ga = 0, gn = 0, gg = 0, refractory_until = -1.0;
  std::size_t next = 0;
  auto g_at = [](double g, double tau, double dt) { return tau > 0 ? g * std::exp(-dt / tau) : 0.0; };
  for (long n = 0; n < steps; ++n) {
    const double t = static_cast<double>(n) * h;
    if (n % per_sample == 0) out.v_mv.push_back(v);
    while (next < volleys.size() && volleys[next].time_ms <= t + h / 2) {
      ga += volleys[next].ampa_ns;
      gn += volleys[next].nmda_ns;
      gg += volleys[next].gaba_ns;
      ++next;
    }
    const double ga2 = g_at(ga, p.tau_ampa_ms, h / 2), gn2 = g_at(gn, p.tau_nmda_ms, h / 2),
                 gg2 = g_at(gg, p.tau_gaba_ms, h / 2);
    const double ga1 = g_at(ga, p.tau_ampa_ms, h), gn1 = g_at(gn, p.tau_nmda_ms, h), gg1 = g_at(gg, p.tau_gaba_ms, h);
    if (t + h / 2 < refractory_until) {
      v = p.el_mv;
    } else {
      const double k1 = dvdt(p, v, ga, gn, gg);
      const double k2 = dvdt(p, v + h / 2 * k1, ga2, gn2, gg2);
      const double k3 = dvdt(p, v + h / 2 * k2, ga2, gn2, gg2);
      const double k4 = dvdt(p, v + h * k3, ga1, gn1, gg1);
      const double v_new = v + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      if (v_new >= p.vthr_mv) {
        const double t_cross = t + h * (p.vthr_mv - v) / (v_new - v);
        out.spikes_ms.push_back(t_cross);
        refractory_until = t_cross + p.refractory_ms;
        v = p.el_mv;
      } else {
        v = v_new;
      }
    }
    ga = ga1;
    gn = gn1;
    gg = gg1;
  }
  return out;
}

// The network's scheme: volleys land at substep starts.
Trace ours(const LifParams& p, const std::vector<Volley>& volleys, double t_end_ms, double dt_ms) {
  const LifStepper stepper(p, dt_ms);
  Trace out;
  double v = p.el_mv, ga = 0, gn = 0, gg = 0;
  int refractory = 0;
  std::size_t next = 0;
  const auto steps = static_cast<long>(std::lround(t_end_ms / dt_ms));
  for (long n = 0; n < steps; ++n) {
    const double t = static_cast<double>(n) * dt_ms;
    out.v_mv.push_back(v);
    while (next < volleys.size() && volleys[next].time_ms <= t + dt_ms / 2) {
      ga += volleys[next].ampa_ns;
      gn += volleys[next].nmda_ns;
      gg += volleys[next].gaba_ns;
      ++next;
    }
    if (stepper.advance(v, ga, gn, gg, refractory)) out.spikes_ms.push_back(t + dt_ms);
  }
  return out;
}

struct Case {
  const char* name;
  LifParams params;
  std::vector<Volley> volleys;
};

std::vector<Volley> train(double period_ms, double first_ms, int count, Volley w) {
  std::vector<Volley> out;
  for (int i = 0; i < count; ++i) out.push_back({first_ms + period_ms * i, w.ampa_ns, w.nmda_ns, w.gaba_ns});
  return out;
}

constexpr double kSubstepMs = 0.5;

// Largest |V - V_ref| at substep boundaries up to `until_ms` (ref sampled every half substep).
double worst_error(const Trace& ref, const Trace& got, double dt_ms, double until_ms) {
  double worst = 0.0;
  const auto stride = static_cast<std::size_t>(std::lround(dt_ms / (kSubstepMs / 2)));
  for (std::size_t n = 0; n * stride < ref.v_mv.size() && static_cast<double>(n) * dt_ms <= until_ms; ++n)
    worst = std::max(worst, std::abs(got.v_mv[n] - ref.v_mv[n * stride]));
  return worst;
}

void compare(const Case& c) {
  SCOPED_TRACE(c.name);
  const double t_end = 40.0;
  const Trace ref = reference(c.params, c.volleys, t_end, kSubstepMs / 2);
  const Trace got = ours(c.params, c.volleys, t_end, kSubstepMs);
  ASSERT_FALSE(ref.spikes_ms.empty());
  ASSERT_FALSE(got.spikes_ms.empty());
  // Detection at the end of the substep that holds the crossing: late by less than a substep.
  const double late = got.spikes_ms[0] - ref.spikes_ms[0];
  EXPECT_GE(late, 0.0);
  EXPECT_LT(late, kSubstepMs);
  // Up to the first spike, V agrees to 5% of the rest-to-threshold gap...
  const double until = std::min(ref.spikes_ms[0], got.spikes_ms[0]) - kSubstepMs;
  const double worst = worst_error(ref, got, kSubstepMs, until);
  EXPECT_LT(worst, 0.05 * (c.params.vthr_mv - c.params.el_mv));
  // ...and the scheme is second order: half the substep, a quarter of the error (+-25%).
  const Trace half = ours(c.params, c.volleys, t_end, kSubstepMs / 2);
  const double worst_half = worst_error(ref, half, kSubstepMs / 2, until);
  EXPECT_GT(worst / worst_half, 3.0);
  EXPECT_LT(worst / worst_half, 5.0);
  std::printf("%s: first spike ref %.4f ms, ours %.4f ms; max |dV| before it %.4f mV (%.4f at half the substep)\n",
              c.name, ref.spikes_ms[0], got.spikes_ms[0], worst, worst_half);
}

TEST(LifNeuron, GranuleCellWithFourMossyFibresMatchesRk4) {
  // Four fibres at 0.18 nS, each firing every 2 ms, arriving together.
  compare({"granule", NetworkParams{}.granule, train(2.0, 1.0, 20, {0, 4 * 0.18, 0, 0})});
}

TEST(LifNeuron, PurkinjeCellWithParallelFibresMatchesRk4) {
  // Three PF spikes per 2 ms at the initial 1.6 nS (the paper network's ~3.4 per step).
  compare({"purkinje", NetworkParams{}.purkinje, train(2.0, 1.0, 20, {0, 3 * 1.6, 0, 0})});
}

TEST(LifNeuron, DcnWithMossyFibresClimbingFibreAndPurkinjeInhibitionMatchesRk4) {
  // 24 active MFs at 0.1 nS every 2 ms, one PC spike with the first volley, then a CF spike.
  std::vector<Volley> v = train(2.0, 1.0, 20, {0, 24 * 0.1, 0, 0});
  v.insert(v.begin() + 1, Volley{2.0, 0.5, 0.25, 0.0});
  v.push_back({1.0, 0, 0, 1.0});
  std::sort(v.begin(), v.end(), [](const Volley& a, const Volley& b) { return a.time_ms < b.time_ms; });
  compare({"dcn", NetworkParams{}.dcn, v});
}

TEST(LifNeuron, NmdaBlockLiftsWithDepolarisation) {
  // Jahr-Stevens: B(0) = 1 / (1 + 1.2 / 3.57); the block lifts as V rises.
  EXPECT_NEAR(nmda_block(0.0), 1.0 / (1.0 + 1.2 / 3.57), 1e-12);
  EXPECT_LT(nmda_block(-70.0), nmda_block(-40.0));
  EXPECT_NEAR(nmda_block(-70.0), 1.0 / (1.0 + std::exp(0.062 * 70.0) * 1.2 / 3.57), 1e-12);
}

TEST(LifNeuron, RefractoryHoldsRestForExactlyItsSubsteps) {
  LifParams p = NetworkParams{}.granule;  // 1 ms = 2 substeps of 0.5 ms
  const LifStepper stepper(p, kSubstepMs);
  double v = p.vthr_mv + 1.0, ga = 100.0, gn = 0, gg = 0;  // drive far above threshold
  int r = 0;
  ASSERT_TRUE(stepper.advance(v, ga, gn, gg, r));
  ga = 100.0;
  EXPECT_FALSE(stepper.advance(v, ga, gn, gg, r));
  EXPECT_EQ(v, p.el_mv);
  ga = 100.0;
  EXPECT_FALSE(stepper.advance(v, ga, gn, gg, r));
  ga = 100.0;
  EXPECT_TRUE(stepper.advance(v, ga, gn, gg, r));
}

}  // namespace
