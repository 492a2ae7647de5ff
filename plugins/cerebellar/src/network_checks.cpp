#include "purkinje/cerebellar/network_checks.hpp"

#include "purkinje/types/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace purkinje::cerebellar {
namespace {

// A whole number of substeps in `ms`, or an error naming the field.
std::int64_t whole_substeps(double ms, double substep_ms, const char* field, std::int64_t min) {
  const double n = ms / substep_ms;
  const auto rounded = static_cast<std::int64_t>(std::llround(n));
  if (!(std::abs(n - static_cast<double>(rounded)) < 1e-9 * std::max(1.0, n)) || rounded < min)
    throw ParameterError(std::string("cerebellar network: ") + field + " = " + std::to_string(ms) +
                                " ms: expected a whole number (>= " + std::to_string(min) + ") of substeps of " +
                                std::to_string(substep_ms) + " ms");
  return rounded;
}

void check_cell(const LifParams& p, const char* cell) {
  if (!(p.c_pf > 0.0 && p.gl_ns > 0.0 && p.tau_ampa_ms > 0.0 && p.tau_nmda_ms >= 0.0 && p.tau_gaba_ms >= 0.0 &&
        p.vthr_mv > p.el_mv))
    throw ParameterError(std::string("cerebellar network: ") + cell +
                                ": expected C > 0, gL > 0, tau_ampa > 0, tau_nmda and tau_gaba >= 0, Vthr > EL");
}

}  // namespace

NetworkTiming check_network(const NetworkShape& shape, const NetworkParams& params) {
  if (shape.joints == 0 || shape.mf_per_variable == 0 || shape.mf_per_variable > 40 || shape.cells_per_side == 0)
    throw ParameterError(
        "cerebellar network: shape: expected joints >= 1, 1 <= mf_per_variable <= 40, cells_per_side >= 1");
  if (shape.gc_count() >= std::numeric_limits<std::uint32_t>::max() / 2)
    throw ParameterError("cerebellar network: shape: too many granule cells for 32-bit indices");
  if (!(params.substep_ms > 0.0))
    throw ParameterError("cerebellar network: substep_ms: expected > 0");
  check_cell(params.granule, "granule");
  check_cell(params.purkinje, "purkinje");
  check_cell(params.dcn, "dcn");
  const double dt = params.substep_ms;
  NetworkTiming t;
  t.substeps_per_step = static_cast<std::size_t>(whole_substeps(params.step_ms, dt, "step_ms", 1));
  t.delay_substeps = whole_substeps(params.synaptic_delay_ms, dt, "synaptic_delay_ms", 1);
  whole_substeps(params.purkinje.refractory_ms, dt, "purkinje refractory_ms", 0);
  whole_substeps(params.dcn.refractory_ms, dt, "dcn refractory_ms", 0);
  whole_substeps(params.granule.refractory_ms, dt, "granule refractory_ms", 0);
  const auto& w = params.weights;
  if (!(w.pf_pc_min_ns <= w.pf_pc_init_ns && w.pf_pc_init_ns <= w.pf_pc_max_ns))
    throw ParameterError("cerebellar network: pf_pc weights: expected min <= init <= max");
  const auto& pl = params.plasticity;
  if (!(pl.ltd_dk_ms >= 0.0 && pl.ltd_tau_ms > pl.ltd_dk_ms && pl.ltd_window_ms > pl.ltd_dk_ms) ||
      pl.ltd_history_capacity == 0)
    throw ParameterError(
        "cerebellar network: ltd: expected 0 <= dk < tau, window > dk and history capacity >= 1");
  return t;
}

}  // namespace purkinje::cerebellar
