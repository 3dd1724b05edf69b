#include "alloc/counting_allocator.h"

#include <execinfo.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>

#if defined(__SANITIZE_ADDRESS__)
#define HANDAR_COUNTING_ALLOCATOR 0
#else
#define HANDAR_COUNTING_ALLOCATOR 1
#endif

namespace handar::alloc_test {
namespace {

std::atomic<int> active_scopes{0};
std::atomic<int64_t> allocation_count{0};

}  // namespace

bool CountingAvailable() { return HANDAR_COUNTING_ALLOCATOR != 0; }

CountingScope::CountingScope() : start_(allocation_count.load()) { ++active_scopes; }
CountingScope::~CountingScope() { --active_scopes; }
int64_t CountingScope::allocations() const { return allocation_count.load() - start_; }

}  // namespace handar::alloc_test

#if HANDAR_COUNTING_ALLOCATOR
// glibc's own implementations, which the replacements below forward to. Defining the C
// allocation functions in the executable overrides them for every shared library too.
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void __libc_free(void* p);
}

namespace {
// HANDAR_ALLOC_TRACE=1 in the environment: each counted allocation also writes its call
// stack to stderr (symbolise with addr2line or `c++filt`), to find where a stage allocates.
thread_local bool in_trace = false;

void Trace() {
  static const bool enabled = [] {
    const char* v = std::getenv("HANDAR_ALLOC_TRACE");
    return v && v[0] == '1';
  }();
  if (!enabled || in_trace) return;
  in_trace = true;  // backtrace() may allocate on its first call
  void* frames[24];
  const int n = backtrace(frames, 24);
  static const char kMark[] = "-- counted allocation\n";
  (void)!write(2, kMark, sizeof kMark - 1);
  backtrace_symbols_fd(frames, n, 2);
  in_trace = false;
}

inline void Count() {
  if (handar::alloc_test::active_scopes.load(std::memory_order_relaxed) > 0) {
    handar::alloc_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
    Trace();
  }
}
}  // namespace

extern "C" {
void* malloc(size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) {
  Count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) {
  Count();
  return __libc_realloc(p, size);
}
void* memalign(size_t alignment, size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  Count();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (!p && size != 0) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}
#endif
