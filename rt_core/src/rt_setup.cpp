#include "purkinje/rt_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace purkinje {
namespace {

// Touches the stack now so the loop never takes a page fault growing it.
void prefault_stack() {
  constexpr std::size_t kStackBytes = 256 * 1024;
  unsigned char stack[kStackBytes];
  std::memset(stack, 0, sizeof(stack));
  asm volatile("" : : "r"(stack) : "memory");  // keeps the writes
}

}  // namespace

RtReport apply_rt_options(const RtOptions& options) {
  RtReport report;
  if (!options.enabled) return report;

  const int min_priority = sched_get_priority_min(SCHED_FIFO);
  const int max_priority = sched_get_priority_max(SCHED_FIFO);
  if (options.priority < min_priority || options.priority > max_priority) {
    report.warnings.push_back("SCHED_FIFO priority " + std::to_string(options.priority) + " is outside [" +
                              std::to_string(min_priority) + ", " + std::to_string(max_priority) +
                              "]; running with normal scheduling");
  } else {
    sched_param param{};
    param.sched_priority = options.priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err == 0) {
      report.fifo_granted = true;
      report.priority = options.priority;
    } else {
      report.warnings.push_back("SCHED_FIFO priority " + std::to_string(options.priority) +
                                " refused: " + std::strerror(err) +
                                " (need CAP_SYS_NICE or an rtprio limit); running with normal scheduling");
    }
  }

  if (options.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      report.memory_locked = true;
      prefault_stack();
    } else {
      report.warnings.push_back(std::string("mlockall refused: ") + std::strerror(errno) +
                                " (need CAP_IPC_LOCK or a memlock limit); memory may be paged out");
    }
  }

  if (options.cpu >= 0) {
    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    if (options.cpu >= CPU_SETSIZE || (cpus > 0 && options.cpu >= cpus)) {
      report.warnings.push_back("CPU " + std::to_string(options.cpu) + " does not exist (" +
                                std::to_string(cpus) + " online); affinity left unchanged");
    } else {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(options.cpu, &set);
      const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
      if (err == 0) {
        report.affinity_set = true;
      } else {
        report.warnings.push_back("pinning to CPU " + std::to_string(options.cpu) + " refused: " +
                                  std::strerror(err) + "; affinity left unchanged");
      }
    }
  }
  return report;
}

}  // namespace purkinje
