// One job at a time on a second core, handed over without locks or system calls: post()
// and wait() are two sequence counters both threads spin on. The worker, not the RT
// thread, naps when no job has come for a while. The one exception: a wait() that has spun
// ~50 us (the worker is not running, so the machine is oversubscribed, never the case on an
// RT deployment with a core per thread) yields its core rather than spin out its time slice.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>

namespace purkinje::cerebellar {

class StepWorker {
 public:
  // Off-RT: starts the thread. `job` runs on it, once per post().
  explicit StepWorker(std::function<void()> job);
  // Off-RT: finishes the posted job, stops and joins.
  ~StepWorker();
  StepWorker(const StepWorker&) = delete;
  StepWorker& operator=(const StepWorker&) = delete;

  // RT: runs the job once. The previous job must have been waited for.
  void post() noexcept;
  // RT: returns once the posted job has finished (at once if none is posted); its writes
  // are then visible to the caller.
  void wait() const noexcept;

 private:
  void run();

  std::function<void()> job_;
  alignas(64) std::atomic<std::uint64_t> posted_{0};
  alignas(64) std::atomic<std::uint64_t> done_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// CPUs this process may run on (its affinity mask): a second one is what the worker needs.
unsigned usable_cpus() noexcept;

}  // namespace purkinje::cerebellar
