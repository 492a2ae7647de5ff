#include "purkinje/cerebellar/memory_need.hpp"

#include "purkinje/types/error.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace purkinje::cerebellar {
namespace {

// Per granule cell: potential, refractory count, class membership and the fast engine's
// spike slots (4 substeps x 8 B) — an upper bound of what both engines hold per cell.
constexpr std::size_t kBytesPerGranule = 64;
// Per PC/DCN pair: a dozen doubles of potentials, conductances and counters.
constexpr std::size_t kBytesPerPurkinje = 128;
constexpr std::size_t kBytesPerHistoryEntry = 16;  // one PF arrival: cell index + substep

double megabytes(std::size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

}  // namespace

MemoryNeed network_memory_need(const NetworkShape& shape, std::size_t ltd_history_capacity) {
  MemoryNeed need;
  need.weights_bytes = shape.gc_count() * shape.pc_count() * sizeof(float);
  need.total_bytes = need.weights_bytes + shape.gc_count() * kBytesPerGranule +
                     shape.pc_count() * kBytesPerPurkinje + ltd_history_capacity * kBytesPerHistoryEntry;
  return need;
}

std::size_t mem_available_bytes(const std::string& meminfo_text) {
  std::istringstream in(meminfo_text);
  for (std::string key; in >> key;) {
    std::size_t value = 0;
    std::string unit;
    if (key == "MemAvailable:" && (in >> value >> unit)) return unit == "kB" ? value * 1024 : value;
    in.ignore(1 << 16, '\n');
  }
  return 0;
}

void check_memory(const MemoryNeed& need, std::size_t available_bytes) {
  if (available_bytes == 0 || need.total_bytes <= available_bytes) return;
  char text[256];
  std::snprintf(text, sizeof text,
                "cerebellar: the network needs about %.0f MB (%.0f MB of PF-PC weights) but this machine has "
                "%.0f MB available (MemAvailable in /proc/meminfo)",
                megabytes(need.total_bytes), megabytes(need.weights_bytes), megabytes(available_bytes));
  throw ResourceError(text);
}

}  // namespace purkinje::cerebellar
