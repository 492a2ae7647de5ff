// This process's memory, as the benches and the soak report it: the resident set now
// (/proc/self/statm) and its peak so far (getrusage's ru_maxrss), in MiB. Off-RT: read between
// trials or after a bench, never in the loop's path.
#pragma once

namespace purkinje::app {

struct ProcessMemory {
  double resident_mib = 0.0;  // 0 when /proc/self/statm cannot be read
  double peak_mib = 0.0;
};

ProcessMemory process_memory();

}  // namespace purkinje::app
