// `handar bench`: per-stage timings. The benchmark cases live in bench/ and are run by
// the program handar-bench beside this binary (bench/bench_runner.cc), so the product
// does not link them; this command checks its options and hands them over.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "app/bench_options.h"
#include "app/cli_common.h"
#include "core/errors.h"

namespace handar {
namespace {

// handar-bench in the folder of the running handar binary (build/ in a build tree, the
// bin/ folder once installed).
std::filesystem::path BenchRunnerPath() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw RuntimeFailure("bench: cannot locate the handar binary: " + error.message());
  return self.parent_path() / "handar-bench";
}

int RunBench(const BenchOptions& options, const std::string& config_path) {
  const std::filesystem::path runner = BenchRunnerPath();
  if (!std::filesystem::is_regular_file(runner))
    throw RuntimeFailure("bench: " + runner.string() +
                         " is not built (the benchmark cases: `make bench` builds and runs them)");
  std::vector<std::string> args = {runner.string(), "--repetitions",
                                   std::to_string(options.repetitions), "--filter", options.filter};
  if (options.json) args.push_back("--json");
  if (!config_path.empty()) args.insert(args.end(), {"--config", config_path});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  throw RuntimeFailure("bench: cannot run " + runner.string());
}

}  // namespace

void AddBenchCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<BenchOptions>();
  CLI::App* command = AddCommand(
      app, "bench", "per-stage timings (medians over repetitions; runs handar-bench)", common,
      exit_code, [options, common](const Config&) { return RunBench(*options, common->config_path); });
  AddBenchOptions(command, options.get());
}

}  // namespace handar
