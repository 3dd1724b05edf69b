// libFuzzer entry for an executable linked with exactly one target source (make fuzz).
#include <cstdio>
#include <cstdlib>

#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const handar::fuzz::Target target = [] {
    if (handar::fuzz::Targets().size() != 1) {
      std::fprintf(stderr, "fuzz: link exactly one target into a libFuzzer executable\n");
      std::abort();
    }
    return handar::fuzz::Targets().front();
  }();
  target.run(std::span(data, size));
  return 0;
}
