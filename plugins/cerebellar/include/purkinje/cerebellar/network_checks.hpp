// Configure-time checks of a network's shape and parameters, shared by both engines.
#pragma once

#include <cstddef>
#include <cstdint>

#include "purkinje/cerebellar/network_params.hpp"
#include "purkinje/cerebellar/network_shape.hpp"

namespace purkinje::cerebellar {

struct NetworkTiming {
  std::size_t substeps_per_step = 4;
  std::int64_t delay_substeps = 2;
};

// Off-RT: throws ParameterError naming the field and the expected form.
NetworkTiming check_network(const NetworkShape& shape, const NetworkParams& params);

}  // namespace purkinje::cerebellar
