#include "alloc/counting_allocator.h"

#include <atomic>
#include <cerrno>
#include <cstddef>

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
inline void Count() {
  if (handar::alloc_test::active_scopes.load(std::memory_order_relaxed) > 0)
    handar::alloc_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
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
