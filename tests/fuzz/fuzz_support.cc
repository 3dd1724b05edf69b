#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "fuzz_target.h"

namespace handar::fuzz {
namespace fs = std::filesystem;

std::vector<Target>& Targets() {
  static std::vector<Target> targets;
  return targets;
}

void ExpectAcceptedOrInputError(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const Error& e) {
    if (e.code() == ExitCode::kBadInput) return;
    std::fprintf(stderr, "fuzz: bad input reported as a runtime failure (exit %d): %s\n",
                 static_cast<int>(e.code()), e.what());
    std::abort();
  }
}

const std::string& ScratchDir() {
  // Never destroyed: the exit handler below still needs it after static destruction.
  static const std::string& dir = *new std::string([] {
    const fs::path base =
        fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    const fs::path path = base / ("handar-fuzz-" + std::to_string(getpid()));
    fs::create_directories(path);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(ScratchDir(), ignored);
    });
    return path.string();
  }());
  return dir;
}

std::string WriteScratchFile(const std::string& relative, std::span<const uint8_t> data) {
  const fs::path path = fs::path(ScratchDir()) / relative;
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path.string();
}

std::string WriteScratchFile(const std::string& relative, const std::string& text) {
  return WriteScratchFile(relative,
                          std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

}  // namespace handar::fuzz
