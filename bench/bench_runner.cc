// handar-bench: the per-stage benchmarks of bench/, reported as medians over repetitions,
// with each stage's time as a multiple of the reference pass measured in the same run.
// `handar bench` runs this program (it lies beside the handar binary), so the product
// does not link the benchmark cases; bench/ depends on src/, never the other way.
#include <benchmark/benchmark.h>

#include <iomanip>
#include <iostream>
#include <map>

#include "app/bench_options.h"
#include "app/cli_common.h"
#include "app/json_out.h"
#include "bench/capture_bench.h"
#include "bench/pose_bench.h"
#include "bench/render_bench.h"
#include "bench/thermal_bench.h"
#include "bench/vision_bench.h"

namespace handar {
namespace {

// Keeps the median aggregate of every benchmark, in milliseconds (with one repetition,
// which has no aggregates, the run itself).
class MedianCollector : public benchmark::BenchmarkReporter {
 public:
  explicit MedianCollector(bool single_run) : single_run_(single_run) {}
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) errors.push_back(run.benchmark_name() + ": " + run.error_message);
      const bool median = single_run_
                              ? run.run_type == Run::RT_Iteration
                              : run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (median && !run.error_occurred)
        medians.emplace_back(run.run_name.function_name, run.GetAdjustedRealTime());
    }
  }
  std::vector<std::pair<std::string, double>> medians;  // in the benchmark's unit (ms)
  std::vector<std::string> errors;

 private:
  bool single_run_;
};

int RunBench(const BenchOptions& options, const Config& config) {
  std::string program = "handar", filter = "--benchmark_filter=" + options.filter;
  char* argv[] = {program.data(), filter.data()};
  int argc = 2;
  benchmark::Initialize(&argc, argv);
  RegisterVisionBenchmarks(config.features, options.repetitions);
  RegisterRenderBenchmarks(options.repetitions);
  RegisterCaptureBenchmarks(options.repetitions);
  RegisterPoseBenchmarks(config.pose, options.repetitions);
  RegisterThermalBenchmarks(config.touch, options.repetitions);
  MedianCollector collector(options.repetitions == 1);
  benchmark::RunSpecifiedBenchmarks(&collector);
  benchmark::ClearRegisteredBenchmarks();
  for (const std::string& e : collector.errors) PrintError("bench: " + e);

  // name is "stage/size"; the reference of a size is "reference_cvtcolor/size".
  std::map<std::string, double> reference;
  for (const auto& [name, ms] : collector.medians)
    if (name.rfind("reference_", 0) == 0) reference[name.substr(name.find('/') + 1)] = ms;
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& [name, ms] : collector.medians) {
    const std::string size = name.substr(name.find('/') + 1);
    const double ratio = reference.count(size) ? ms / reference[size] : 0;
    out.push_back({{"name", name},
                   {"median_ms", RoundTo(ms, 0.0001)},
                   {"x_reference", RoundTo(ratio, 0.01)},
                   {"repetitions", options.repetitions}});
  }
  if (options.json) {
    std::cout << nlohmann::ordered_json{{"benchmarks", out}}.dump() << std::endl;
  } else {
    std::cout << std::left << std::setw(32) << "stage/frame" << std::right << std::setw(12)
              << "median ms" << std::setw(14) << "x reference"
              << "\n";
    for (const auto& row : out)
      std::cout << std::left << std::setw(32) << row["name"].get<std::string>() << std::right
                << std::setw(12) << std::fixed << std::setprecision(3)
                << row["median_ms"].get<double>() << std::setw(14) << std::setprecision(2)
                << row["x_reference"].get<double>() << "\n";
    std::cout << "(medians of " << options.repetitions
              << " repetitions; reference = one cvtColor BGR->YCrCb pass over the same frame)\n";
  }
  return collector.errors.empty() ? 0 : static_cast<int>(ExitCode::kRuntimeFailure);
}

}  // namespace
}  // namespace handar

// The options are those of `handar bench` (src/app/cmd_bench.cc), which passes them on.
int main(int argc, char** argv) {
  CLI::App app{"handar-bench: per-stage timings (what `handar bench` runs)"};
  auto common = std::make_shared<handar::CommonOptions>();
  auto options = std::make_shared<handar::BenchOptions>();
  app.add_option("--config", common->config_path, "config file (JSON)");
  AddBenchOptions(&app, options.get());
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    handar::PrintError(std::string(e.what()) + " (see --help)");
    return static_cast<int>(handar::ExitCode::kBadInput);
  }
  return handar::RunGuarded(
      [&] { return handar::RunBench(*options, common->LoadConfig()); });
}
