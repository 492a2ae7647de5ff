// Every number of the spiking network, defaulting to the paper (Table I, eqs. 8-17) and the
// authors' published neuron files (EDLUT's model files of the paper's network).
#pragma once

#include <cstddef>

#include "purkinje/cerebellar/lif_neuron.hpp"

namespace purkinje::cerebellar {

// Synaptic weights, nS (Table I).
struct SynapseWeights {
  double mf_gc_ns = 0.18;
  double mf_dcn_ns = 0.1;
  double pf_pc_init_ns = 1.6;
  double pf_pc_min_ns = 0.0;
  double pf_pc_max_ns = 5.0;
  double pc_dcn_ns = 1.0;  // GABA
  double cf_pc_ns = 0.0;   // the CF teaches the PC; it does not drive it
  double cf_dcn_ampa_ns = 0.5;
  double cf_dcn_nmda_ns = 0.25;
};

// PF-PC plasticity (eqs. 15-17).
struct PlasticityParams {
  bool learning = true;
  double ltp_ns = 0.002;    // alpha, per PF spike
  double ltd_ns = -0.001;   // beta, per CF spike times the kernel sum
  double ltd_tau_ms = 100.0;
  double ltd_dk_ms = 70.0;
  // The kernel is below 1e-3 of its peak past -tau - 10 (tau - dk) = -400 ms (paper).
  double ltd_window_ms = 400.0;
  // PF spikes remembered for LTD; ~10x the paper network's ~1,700 PF spikes/s over 400 ms.
  std::size_t ltd_history_capacity = 8192;
};

struct NetworkParams {
  LifParams granule{2.0, 1.0, -65.0, -50.0, 0.0, -80.0, 1.0, 0.0, 0.0, 1.0};
  LifParams purkinje{100.0, 6.0, -70.0, -52.0, 0.0, -80.0, 1.2, 0.0, 0.0, 2.0};
  LifParams dcn{2.0, 0.2, -70.0, -40.0, 0.0, -80.0, 0.5, 14.0, 10.0, 1.0};
  SynapseWeights weights;
  PlasticityParams plasticity;
  double step_ms = 2.0;           // the control period: inputs and outputs once per step
  double substep_ms = 0.5;        // integration substep
  double synaptic_delay_ms = 1.0;  // on every connection (published configuration)
};

}  // namespace purkinje::cerebellar
