// What the network needs in memory, known before it allocates, and the check against what the
// machine has: an embedded board too small for 36 M synapses fails at configure, not mid-run.
#pragma once

#include <cstddef>
#include <string>

#include "purkinje/cerebellar/network_shape.hpp"

namespace purkinje::cerebellar {

struct MemoryNeed {
  std::size_t weights_bytes = 0;  // the PF-PC synapses, float32, one row per granule cell
  std::size_t total_bytes = 0;    // weights plus every per-cell and per-spike array
};

MemoryNeed network_memory_need(const NetworkShape& shape, std::size_t ltd_history_capacity);

// MemAvailable from the text of /proc/meminfo, in bytes; 0 when the field is absent.
std::size_t mem_available_bytes(const std::string& meminfo_text);

// Throws ResourceError naming both figures when the need exceeds what is available;
// available 0 means unknown (no /proc): no check.
void check_memory(const MemoryNeed& need, std::size_t available_bytes);

}  // namespace purkinje::cerebellar
