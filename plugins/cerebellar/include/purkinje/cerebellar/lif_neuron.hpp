// Conductance-based leaky integrate-and-fire neuron (paper eqs. 8-14). Units: mV, nS, pF, ms
// (nS * mV = pA and pF * mV / ms = pA, so no conversion factors appear).
//
// Integration over a substep dt: each conductance decays exactly, g(t+dt) = g e^{-dt/tau};
// the membrane sees the conductances frozen at their exact mean over the substep
// (g tau/dt (1 - e^{-dt/tau})) and the NMDA block frozen at the substep's start, then
// V is advanced by exponential Euler, V(t+dt) = V_inf + (V - V_inf) e^{-dt G/C}: exact for
// constant conductances and unconditionally stable. A spike is detected at a substep's end;
// the refractory period is a whole number of substeps (configure checks), so it is exact.
#pragma once

#include <cmath>

namespace purkinje::cerebellar {

struct LifParams {
  double c_pf = 2.0;
  double gl_ns = 1.0;
  double el_mv = -65.0;
  double vthr_mv = -50.0;
  double e_exc_mv = 0.0;
  double e_inh_mv = -80.0;
  double tau_ampa_ms = 1.0;
  double tau_nmda_ms = 0.0;  // 0: the cell has no such receptor
  double tau_gaba_ms = 0.0;
  double refractory_ms = 1.0;
};

// Magnesium block of the NMDA channel, Jahr & Stevens (1990) with [Mg2+] = 1.2 mM.
// The paper prints exp(+62 V); that inverts the block (it would open on hyperpolarisation),
// so we use the published Jahr-Stevens sign: the block lifts as the cell depolarises.
inline double nmda_block(double v_mv) noexcept {
  return 1.0 / (1.0 + std::exp(-0.062 * v_mv) * (1.2 / 3.57));
}

// Exact per-substep factors of one exponentially decaying conductance.
struct ReceptorStep {
  double decay = 0.0;  // g(t + dt) = decay * g(t)
  double mean = 0.0;   // mean of g over the substep = mean * g(t)
};

inline ReceptorStep receptor_step(double tau_ms, double dt_ms) noexcept {
  if (!(tau_ms > 0.0)) return {};
  const double decay = std::exp(-dt_ms / tau_ms);
  return {decay, tau_ms / dt_ms * (1.0 - decay)};
}

// Everything a substep needs that does not change between substeps.
struct LifStepper {
  LifParams p;
  double dt_ms = 0.5;
  ReceptorStep ampa, nmda, gaba;
  int refractory_substeps = 2;

  LifStepper() = default;
  LifStepper(const LifParams& params, double substep_ms) noexcept
      : p(params), dt_ms(substep_ms), ampa(receptor_step(params.tau_ampa_ms, substep_ms)),
        nmda(receptor_step(params.tau_nmda_ms, substep_ms)),
        gaba(receptor_step(params.tau_gaba_ms, substep_ms)),
        refractory_substeps(static_cast<int>(std::lround(params.refractory_ms / substep_ms))) {}

  // Advances one cell by one substep (conductances already hold this substep's arrivals);
  // true when it fires at the substep's end. `shared_ampa_mean_ns`: an AMPA mean from a
  // trace kept outside the cell (one trace for inputs every cell receives alike).
  bool advance(double& v_mv, double& g_ampa, double& g_nmda, double& g_gaba, int& refractory_left,
               double shared_ampa_mean_ns = 0.0) const noexcept {
    const double ga = g_ampa * ampa.mean + shared_ampa_mean_ns;
    const double gn = g_nmda > 0.0 ? g_nmda * nmda.mean * nmda_block(v_mv) : 0.0;
    const double gg = g_gaba * gaba.mean;
    g_ampa *= ampa.decay;
    g_nmda *= nmda.decay;
    g_gaba *= gaba.decay;
    if (refractory_left > 0) {
      --refractory_left;
      v_mv = p.el_mv;
      return false;
    }
    const double g_total = p.gl_ns + ga + gn + gg;
    const double v_inf = (p.gl_ns * p.el_mv + (ga + gn) * p.e_exc_mv + gg * p.e_inh_mv) / g_total;
    v_mv = v_inf + (v_mv - v_inf) * std::exp(-dt_ms * g_total / p.c_pf);
    if (v_mv < p.vthr_mv) return false;
    v_mv = p.el_mv;
    refractory_left = refractory_substeps;
    return true;
  }
};

}  // namespace purkinje::cerebellar
