// handar_fuzz_replay: the fuzz targets without libFuzzer, for `make test`. Runs every file
// of a corpus through a target, then seeded random mutations of them (bit and byte
// changes, interesting values, inserted, erased and repeated ranges, splices of two
// files, numbers and keywords swapped for edge cases). An input that crashes or escapes
// the target is written to fuzz-crash-<target>-<n> in the working directory first.
//
//   handar_fuzz_replay --list
//   handar_fuzz_replay TARGET CORPUS_DIR [--mutations N] [--seed S] [--max-len BYTES]
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "fuzz_target.h"

namespace handar::fuzz {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

// The input being run, for the crash handler (which may only make async-signal-safe calls).
const Bytes* current_input = nullptr;
char crash_path[256] = {};

void SaveCurrentInput() {
  if (!current_input) return;
  const int fd = open(crash_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  size_t written = 0;
  while (written < current_input->size()) {
    const ssize_t n = write(fd, current_input->data() + written, current_input->size() - written);
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  close(fd);
  const char note[] = "fuzz: the failing input is in ";
  [[maybe_unused]] ssize_t ignored = write(2, note, sizeof note - 1);
  ignored = write(2, crash_path, strlen(crash_path));
  ignored = write(2, "\n", 1);
}

void OnFatalSignal(int signal) {
  SaveCurrentInput();
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

Bytes ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Replacements that reach the edges of number parsing and validation.
const std::vector<std::string>& Tokens() {
  static const std::vector<std::string> tokens = {
      "0",        "-1",         "1",          "-0",          "1e309",      "-1e309",
      "nan",      "NaN",        ".nan",       "inf",         "-inf",       ".inf",
      "-.inf",    "2147483647", "2147483648", "-2147483649", "4294967296", "99999999999999999999",
      "1e-320",   "0.5",        "65535",      "65536",       "16384",      "null",
      "true",     "false",      "\"\"",       "[]",          "{}",         "[[]]",
      "{\"\":0}", "\"x\"",      "\xff\xfe",   "\\u0000",     "../",        "/dev/null",
      "/",        "%YAML:1.0\n"};
  return tokens;
}

class Mutator {
 public:
  Mutator(const std::vector<Bytes>& corpus, uint64_t seed, size_t max_len)
      : corpus_(corpus), rng_(seed), max_len_(max_len) {}

  Bytes Next() {
    Bytes data = Pick();
    if (Chance(8) && corpus_.size() > 1) Splice(&data);
    const int steps = 1 + static_cast<int>(Uniform(4));
    for (int i = 0; i < steps; ++i) Mutate(&data);
    if (data.size() > max_len_) data.resize(max_len_);
    return data;
  }

 private:
  size_t Uniform(size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng_);
  }
  bool Chance(int one_in) { return Uniform(static_cast<size_t>(one_in)) == 0; }
  const Bytes& Pick() { return corpus_[Uniform(corpus_.size())]; }

  void Splice(Bytes* data) {
    const Bytes& other = Pick();
    const size_t cut = Uniform(data->size() + 1);
    const size_t from = Uniform(other.size() + 1);
    data->resize(cut);
    data->insert(data->end(), other.begin() + static_cast<long>(from), other.end());
  }

  // A run of digits (with sign, point and exponent) or letters around a random position.
  bool TokenAt(const Bytes& data, size_t* begin, size_t* end) {
    if (data.empty()) return false;
    const auto in_token = [](uint8_t c) {
      return std::isalnum(c) || c == '.' || c == '-' || c == '+' || c == '_';
    };
    size_t p = Uniform(data.size());
    for (size_t tries = 0; tries < 64 && !in_token(data[p]); ++tries) p = Uniform(data.size());
    if (!in_token(data[p])) return false;
    *begin = p;
    *end = p;
    while (*begin > 0 && in_token(data[*begin - 1])) --*begin;
    while (*end < data.size() && in_token(data[*end])) ++*end;
    return true;
  }

  void Mutate(Bytes* data) {
    const size_t size = data->size();
    switch (Uniform(9)) {
      case 0:  // flip a bit
        if (size) (*data)[Uniform(size)] ^= static_cast<uint8_t>(1u << Uniform(8));
        break;
      case 1:  // a random byte
        if (size) (*data)[Uniform(size)] = static_cast<uint8_t>(Uniform(256));
        break;
      case 2: {  // an interesting little-endian value
        static const uint32_t values[] = {0,      1,      0x7f,       0x80,       0xff,      0x7fff,
                                          0x8000, 0xffff, 0x7fffffff, 0x80000000, 0xffffffff};
        if (size < 4) break;
        const uint32_t v = values[Uniform(std::size(values))];
        const size_t at = Uniform(size - 3);
        const size_t width = size_t{1} << Uniform(3);
        for (size_t i = 0; i < width && at + i < size; ++i)
          (*data)[at + i] = static_cast<uint8_t>(v >> (8 * i));
        break;
      }
      case 3: {  // insert random bytes
        const size_t at = Uniform(size + 1), n = 1 + Uniform(16);
        Bytes insert(n);
        for (uint8_t& b : insert) b = static_cast<uint8_t>(Uniform(256));
        data->insert(data->begin() + static_cast<long>(at), insert.begin(), insert.end());
        break;
      }
      case 4: {  // erase a range
        if (!size) break;
        const size_t at = Uniform(size), n = 1 + Uniform(std::min<size_t>(size - at, 64));
        data->erase(data->begin() + static_cast<long>(at),
                    data->begin() + static_cast<long>(at + n));
        break;
      }
      case 5: {  // repeat a range
        if (!size) break;
        const size_t at = Uniform(size), n = 1 + Uniform(std::min<size_t>(size - at, 64));
        const Bytes range(data->begin() + static_cast<long>(at),
                          data->begin() + static_cast<long>(at + n));
        const size_t to = Uniform(size + 1);
        data->insert(data->begin() + static_cast<long>(to), range.begin(), range.end());
        break;
      }
      case 6:  // truncate
        data->resize(Uniform(size + 1));
        break;
      default: {  // a token (number, keyword) replaced by an edge case
        size_t begin, end;
        const std::string& token = Tokens()[Uniform(Tokens().size())];
        if (!TokenAt(*data, &begin, &end)) {
          const size_t at = Uniform(size + 1);
          data->insert(data->begin() + static_cast<long>(at), token.begin(), token.end());
          break;
        }
        data->erase(data->begin() + static_cast<long>(begin),
                    data->begin() + static_cast<long>(end));
        data->insert(data->begin() + static_cast<long>(begin), token.begin(), token.end());
      }
    }
  }

  const std::vector<Bytes>& corpus_;
  std::mt19937_64 rng_;
  size_t max_len_;
};

int Usage() {
  std::fprintf(stderr,
               "usage: handar_fuzz_replay --list | TARGET CORPUS_DIR [--mutations N] [--seed S] "
               "[--max-len BYTES]\n");
  return 2;
}

int Run(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--list") {
    for (const Target& t : Targets()) std::printf("%s\n", t.name);
    return 0;
  }
  if (argc < 3) return Usage();
  const std::string name = argv[1];
  const fs::path corpus_dir = argv[2];
  long mutations = 1000;
  uint64_t seed = 1;
  size_t max_len = 1 << 20;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--mutations")
      mutations = std::atol(argv[i + 1]);
    else if (flag == "--seed")
      seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (flag == "--max-len")
      max_len = std::strtoull(argv[i + 1], nullptr, 10);
    else
      return Usage();
  }
  const auto target = std::find_if(Targets().begin(), Targets().end(),
                                   [&](const Target& t) { return name == t.name; });
  if (target == Targets().end()) {
    std::fprintf(stderr, "handar_fuzz_replay: no target '%s' (see --list)\n", name.c_str());
    return 2;
  }
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(corpus_dir, ec))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "handar_fuzz_replay: no corpus files in %s\n", corpus_dir.c_str());
    return 2;
  }
  std::vector<Bytes> corpus;
  for (const fs::path& f : files) corpus.push_back(ReadFile(f));

#if defined(__SANITIZE_ADDRESS__)
  // The sanitizer's own handlers report memory faults; only aborts are ours to catch.
  for (int s : {SIGABRT}) std::signal(s, OnFatalSignal);
#else
  for (int s : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL}) std::signal(s, OnFatalSignal);
#endif
  std::set_terminate([] {
    if (const std::exception_ptr e = std::current_exception()) {
      try {
        std::rethrow_exception(e);
      } catch (const std::exception& x) {
        std::fprintf(stderr, "fuzz: uncaught exception: %s\n", x.what());
      } catch (...) {
        std::fprintf(stderr, "fuzz: uncaught exception of unknown type\n");
      }
    }
    std::abort();
  });

  long run = 0;
  const auto execute = [&](const Bytes& input) {
    std::snprintf(crash_path, sizeof crash_path, "fuzz-crash-%s-%ld", name.c_str(), run);
    current_input = &input;
    target->run(std::span(input.data(), input.size()));
    current_input = nullptr;
    ++run;
  };
  for (const Bytes& input : corpus) execute(input);
  Mutator mutator(corpus, seed, max_len);
  for (long i = 0; i < mutations; ++i) execute(mutator.Next());
  std::printf("%s: %ld inputs (%zu corpus files, %ld mutations, seed %llu), no finding\n",
              name.c_str(), run, corpus.size(), mutations, static_cast<unsigned long long>(seed));
  return 0;
}

}  // namespace
}  // namespace handar::fuzz

int main(int argc, char** argv) { return handar::fuzz::Run(argc, argv); }
