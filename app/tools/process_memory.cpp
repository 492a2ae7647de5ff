#include "tools/process_memory.hpp"

#include <sys/resource.h>

#include "run/memory_watchdog.hpp"

namespace purkinje::app {

ProcessMemory process_memory() {
  constexpr double kMiB = 1024.0 * 1024.0;
  ProcessMemory m;
  m.resident_mib = static_cast<double>(resident_bytes()) / kMiB;
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) == 0) m.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB
  return m;
}

}  // namespace purkinje::app
