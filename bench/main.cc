// `make bench`: the benchmarks with Google Benchmark's own reporters and flags.
#include <benchmark/benchmark.h>

#include "bench/capture_bench.h"
#include "bench/pose_bench.h"
#include "bench/render_bench.h"
#include "bench/thermal_bench.h"
#include "bench/vision_bench.h"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  handar::RegisterVisionBenchmarks(handar::HandFeatureParams{}, 5);
  handar::RegisterRenderBenchmarks(5);
  handar::RegisterCaptureBenchmarks(5);
  handar::RegisterPoseBenchmarks(handar::HandPoseParams{}, 5);
  handar::RegisterThermalBenchmarks(handar::TouchDetectorParams{}, 5);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
