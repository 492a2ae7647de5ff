#include "purkinje/cerebellar/step_worker.hpp"

#include <sched.h>

#include <chrono>
#include <utility>

namespace purkinje::cerebellar {

namespace {

inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield" ::: "memory");
#endif
}

// Idle this long, the worker stops spinning and naps. Faster than real time a job comes
// every 0.1-0.3 ms and it never naps; at 500 Hz it naps between jobs, which is harmless: a
// job is waited for one tick (2 ms) after it was posted.
constexpr auto kSpinBeforeNapping = std::chrono::milliseconds(1);
constexpr auto kNap = std::chrono::microseconds(50);
// A wait this long means the worker is not running (the machine has more runnable threads
// than cores): only then does wait() yield its core to it. The clock is the vDSO's, no syscall.
constexpr auto kSpinBeforeYield = std::chrono::microseconds(50);

}  // namespace

StepWorker::StepWorker(std::function<void()> job) : job_(std::move(job)), thread_([this] { run(); }) {}

StepWorker::~StepWorker() {
  wait();
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

void StepWorker::post() noexcept { posted_.fetch_add(1, std::memory_order_release); }

void StepWorker::wait() const noexcept {
  const std::uint64_t target = posted_.load(std::memory_order_relaxed);
  if (done_.load(std::memory_order_acquire) == target) return;
  const auto start = std::chrono::steady_clock::now();
  for (unsigned spins = 1; done_.load(std::memory_order_acquire) != target; ++spins) {
    cpu_relax();
    if (spins % 64 == 0 && std::chrono::steady_clock::now() - start > kSpinBeforeYield) sched_yield();
  }
}

void StepWorker::run() {
  using Clock = std::chrono::steady_clock;
  auto idle_since = Clock::now();
  std::uint64_t done = 0;
  for (unsigned spins = 0; !stop_.load(std::memory_order_acquire);) {
    if (posted_.load(std::memory_order_acquire) != done) {
      job_();
      done_.store(++done, std::memory_order_release);
      spins = 0;
      idle_since = Clock::now();
      continue;
    }
    cpu_relax();
    if (++spins % 1024 == 0 && Clock::now() - idle_since > kSpinBeforeNapping) std::this_thread::sleep_for(kNap);
  }
}

unsigned usable_cpus() noexcept {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return 1;
  return static_cast<unsigned>(CPU_COUNT(&set));
}

}  // namespace purkinje::cerebellar
