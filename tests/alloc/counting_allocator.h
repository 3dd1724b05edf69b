// A test-only allocator hook: the executable that links counting_allocator.cc has the C
// allocation functions (malloc, calloc, realloc, posix_memalign, ...) replaced by versions
// that count calls while a CountingScope is alive, on any thread. Everything allocates
// through them: operator new (libstdc++ calls malloc), cv::Mat buffers (cv::fastMalloc
// calls posix_memalign) and OpenCV's internal storage. Only tests/alloc links it.
#pragma once

#include <cstdint>

namespace handar::alloc_test {

// False in sanitizer builds, whose runtime owns malloc: the counts are not available.
bool CountingAvailable();

class CountingScope {
 public:
  CountingScope();
  ~CountingScope();
  CountingScope(const CountingScope&) = delete;
  CountingScope& operator=(const CountingScope&) = delete;
  // Allocations since the scope began.
  int64_t allocations() const;

 private:
  int64_t start_;
};

}  // namespace handar::alloc_test
