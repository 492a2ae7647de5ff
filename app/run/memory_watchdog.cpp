#include "run/memory_watchdog.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace purkinje::app {

std::uint64_t memory_growth_limit_bytes(std::uint64_t baseline_bytes) {
  return std::max(kMinMemoryGrowthBytes, baseline_bytes);
}

std::uint64_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0;
  unsigned long long size_pages = 0, resident_pages = 0;
  const int read = std::fscanf(f, "%llu %llu", &size_pages, &resident_pages);
  std::fclose(f);
  if (read != 2) return 0;
  return static_cast<std::uint64_t>(resident_pages) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

MemoryWatchdog::MemoryWatchdog(ControlLoop& loop, double period_s)
    : loop_(loop), baseline_bytes_(resident_bytes()), limit_bytes_(memory_growth_limit_bytes(baseline_bytes_)) {
  if (baseline_bytes_ == 0) return;  // no /proc: nothing to watch
  thread_ = std::thread([this, period_s] { watch(period_s); });
}

MemoryWatchdog::~MemoryWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void MemoryWatchdog::watch(double period_s) {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(period_s));
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, period, [this] { return stop_; })) {
    const std::uint64_t now = resident_bytes();
    if (now <= baseline_bytes_ + limit_bytes_) continue;
    tripped_at_bytes_.store(now, std::memory_order_release);
    tripped_.store(true, std::memory_order_release);
    loop_.request_estop();  // the loop's hold from its next tick, for good; the trial ends under it
    return;
  }
}

}  // namespace purkinje::app
