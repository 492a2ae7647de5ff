// Everything the cerebellar controller reads at configure, from a ControllerConfig:
// parameters with the paper's values as defaults, ranges from the reference envelope.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "purkinje/cerebellar/cerebellum_engine.hpp"
#include "purkinje/cerebellar/climbing_fibre_encoder.hpp"
#include "purkinje/cerebellar/mossy_fibre_encoder.hpp"
#include "purkinje/cerebellar/network_params.hpp"
#include "purkinje/cerebellar/network_shape.hpp"
#include "purkinje/plugin_api/controller_interface.hpp"

namespace purkinje::cerebellar {


// `pipeline`: the network's step on a second core, in parallel with the arm's. The step
// for tick k only needs the afferent-delayed state and its torque is due one efferent
// delay later, so the loop gives the same numbers, bit for bit, either way.
enum class PipelineMode {
  kNever,   // `never` (the default): one thread; a plugin takes no second core unasked
  kAuto,    // `auto`: when the process may use 2 CPUs and the efferent delay is >= 1 step
  kAlways,  // `always`: refuse to configure otherwise
};

struct CerebellarSettings {
  // The arm's joints the network learns, one micro-complex each (`learned_joints`, default
  // all; the paper's Baxter: s0..w1); the others are held by a PD.
  std::vector<std::size_t> learned_joints;
  NetworkShape shape;
  NetworkParams network;
  ClimbingFibreParams climbing;
  std::vector<JointFieldRanges> mf_ranges;
  std::vector<double> error_kp, error_kv;       // instructive signal gains, per learned joint
  std::vector<double> dcn_nm_per_spike;         // alpha_j of eq. 7
  std::size_t dcn_window_steps = 15;
  std::size_t afferent_delay_steps = 25;
  std::size_t efferent_delay_steps = 25;
  std::vector<double> brake_kp, brake_kd;       // supervisor, per learned joint
  std::vector<double> working_min_rad, working_max_rad;
  double held_kp = 10.0;
  double held_kd = 1.0;
  std::string weights_in;                       // empty: start from the initial weights
  EngineKind engine = EngineKind::kFast;        // `engine: fast | reference`
  PipelineMode pipeline = PipelineMode::kNever;
};

// Off-RT. Throws ParameterError naming the parameter (and its file position) on bad input.
CerebellarSettings read_settings(const ControllerConfig& config);

}  // namespace purkinje::cerebellar
