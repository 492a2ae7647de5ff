// Counts heap allocations made by the calling thread while a guard is alive, so a test
// can assert that an RT path allocates nothing. Linking purkinje_test_alloc_guard
// replaces global operator new/delete (every variant) and, outside AddressSanitizer,
// malloc/calloc/realloc/memalign too: an allocation through either route counts.
// Per thread: a logger or worker thread allocating meanwhile does not count, unless the
// test asks for allocations_all_threads().
#pragma once

#include <cstdint>

namespace purkinje::test {

class AllocationGuard {
 public:
  AllocationGuard() noexcept;
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;

  // Allocations on this thread since the guard was made.
  std::uint64_t allocations() const noexcept;
  // Allocations on every thread since the guard was made (a path that hands work to a
  // worker thread; nothing else may run meanwhile).
  std::uint64_t allocations_all_threads() const noexcept;

 private:
  std::uint64_t start_;
  std::uint64_t start_all_;
};

}  // namespace purkinje::test
