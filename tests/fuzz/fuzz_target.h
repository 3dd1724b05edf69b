// Fuzz targets: each feeds arbitrary bytes to one parser of outside input (a file a user
// points handar at, or a camera buffer). A target returns when the parser accepts the
// input or rejects it with an InputError (exit code 2 of the contract); anything else --
// another exception, a crash, a sanitizer report -- is a finding.
//
// One source per target (tests/fuzz/<name>_fuzz.cc, corpus in tests/fuzz/<name>/) serves
// two drivers: libFuzzer (clang, `make fuzz`) and handar_fuzz_replay (the normal compiler,
// part of `make test`), which replays the corpus and runs seeded random mutations.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace handar::fuzz {

using TargetFunction = void (*)(std::span<const uint8_t> data);

struct Target {
  const char* name;
  TargetFunction run;
};

// Every target linked into the executable, in registration order.
std::vector<Target>& Targets();

struct TargetRegistrar {
  TargetRegistrar(const char* name, TargetFunction run) { Targets().push_back({name, run}); }
};

// Runs `parse`; an InputError is the expected rejection, any other handar::Error (a
// runtime failure on bad input: the wrong exit code) is turned into a finding.
void ExpectAcceptedOrInputError(const std::function<void()>& parse);

// A directory of this process for the files a target writes (on /dev/shm when it exists),
// removed at exit.
const std::string& ScratchDir();

// Writes `data` to ScratchDir()/relative (directories created) and returns the path.
std::string WriteScratchFile(const std::string& relative, std::span<const uint8_t> data);
std::string WriteScratchFile(const std::string& relative, const std::string& text);

}  // namespace handar::fuzz

#define HANDAR_FUZZ_TARGET(name)                                             \
  static void HandarFuzzTarget_##name(std::span<const uint8_t> data);        \
  static const ::handar::fuzz::TargetRegistrar handar_fuzz_registrar_##name( \
      #name, HandarFuzzTarget_##name);                                       \
  static void HandarFuzzTarget_##name(std::span<const uint8_t> data)
