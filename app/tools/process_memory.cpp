#include "tools/process_memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <fstream>

namespace purkinje::app {

ProcessMemory process_memory() {
  constexpr double kMiB = 1024.0 * 1024.0;
  ProcessMemory m;
  std::ifstream statm("/proc/self/statm");
  unsigned long long size_pages = 0, resident_pages = 0;
  if (statm >> size_pages >> resident_pages)
    m.resident_mib = static_cast<double>(resident_pages) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / kMiB;
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) == 0) m.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB
  return m;
}

}  // namespace purkinje::app
