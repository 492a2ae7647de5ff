// Real-time scheduling for the calling thread: SCHED_FIFO, locked memory, CPU affinity.
// Off-RT, once before the loop starts. Refusals are warnings, never errors: the loop
// still runs (with worse jitter), and the report says why.
#pragma once

#include <string>
#include <vector>

namespace purkinje {

struct RtOptions {
  bool enabled = false;
  int priority = 80;        // SCHED_FIFO priority
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE) and a pre-faulted stack
  int cpu = -1;             // pin to this CPU; -1 leaves affinity alone
};

struct RtReport {
  bool fifo_granted = false;
  int priority = 0;
  bool memory_locked = false;
  bool affinity_set = false;
  std::vector<std::string> warnings;
};

// Applies `options` to the calling thread; does nothing when !options.enabled.
RtReport apply_rt_options(const RtOptions& options);

}  // namespace purkinje
