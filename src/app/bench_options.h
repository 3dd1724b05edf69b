// The options of `handar bench`, which passes them on to handar-bench (bench/bench_runner.cc):
// one definition for both command lines.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace handar {

struct BenchOptions {
  bool json = false;
  int repetitions = 5;
  std::string filter = ".";
};

inline void AddBenchOptions(CLI::App* app, BenchOptions* options) {
  app->add_flag("--json", options->json, "print the results as one JSON object");
  app->add_option("--repetitions", options->repetitions, "repetitions per benchmark")
      ->check(CLI::Range(1, 100));
  app->add_option("--filter", options->filter, "regular expression selecting benchmarks");
}

}  // namespace handar
