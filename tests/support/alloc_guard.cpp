// Replacement allocators. Kept in the one object file that defines AllocationGuard, so
// linking the guard always links the replacements.
#include "alloc_guard.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define PURKINJE_ALLOC_GUARD_MALLOC 0
#else
#define PURKINJE_ALLOC_GUARD_MALLOC 1
#endif

namespace {

// Trivial thread_local: no constructor, so reading it never allocates itself.
// initial-exec: the executable's static TLS, never __tls_get_addr (which may malloc).
__attribute__((tls_model("initial-exec"))) thread_local std::uint64_t t_allocations = 0;
// Every thread's, for paths that hand work to another thread.
std::atomic<std::uint64_t> g_allocations{0};

inline void note_allocation() noexcept {
  ++t_allocations;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}

#if PURKINJE_ALLOC_GUARD_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* ptr);
}
void* raw_malloc(std::size_t size) noexcept { return __libc_malloc(size); }
void* raw_aligned(std::size_t alignment, std::size_t size) noexcept { return __libc_memalign(alignment, size); }
void raw_free(void* ptr) noexcept { __libc_free(ptr); }
#else
// ASan intercepts malloc; going through it keeps its checks.
void* raw_malloc(std::size_t size) noexcept { return std::malloc(size); }
void* raw_aligned(std::size_t alignment, std::size_t size) noexcept {
  void* p = nullptr;
  return posix_memalign(&p, alignment < sizeof(void*) ? sizeof(void*) : alignment, size) == 0 ? p : nullptr;
}
void raw_free(void* ptr) noexcept { std::free(ptr); }
#endif

void* counted(std::size_t size) noexcept {
  note_allocation();
  return raw_malloc(size == 0 ? 1 : size);
}

void* counted_aligned(std::size_t size, std::align_val_t alignment) noexcept {
  note_allocation();
  return raw_aligned(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
}

void* or_throw(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

namespace purkinje::test {

AllocationGuard::AllocationGuard() noexcept
    : start_(t_allocations), start_all_(g_allocations.load(std::memory_order_relaxed)) {}
AllocationGuard::~AllocationGuard() = default;
std::uint64_t AllocationGuard::allocations() const noexcept { return t_allocations - start_; }
std::uint64_t AllocationGuard::allocations_all_threads() const noexcept {
  return g_allocations.load(std::memory_order_relaxed) - start_all_;
}

}  // namespace purkinje::test

#if PURKINJE_ALLOC_GUARD_MALLOC
extern "C" {
void* malloc(std::size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  note_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) {
  note_allocation();
  return __libc_realloc(ptr, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note_allocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note_allocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void free(void* ptr) { __libc_free(ptr); }
}
#endif

void* operator new(std::size_t size) { return or_throw(counted(size)); }
void* operator new[](std::size_t size) { return or_throw(counted(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted(size); }
void* operator new(std::size_t size, std::align_val_t a) { return or_throw(counted_aligned(size, a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return or_throw(counted_aligned(size, a)); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_aligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_aligned(size, a);
}

void operator delete(void* p) noexcept { raw_free(p); }
void operator delete[](void* p) noexcept { raw_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { raw_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t) noexcept { raw_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { raw_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }
