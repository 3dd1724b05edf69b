#include "bench/thermal_bench.h"

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "synth/thermal_protocol.h"
#include "synth/thermal_scene.h"
#include "thermal/kurz_detector.h"

namespace handar {
namespace {

// Frames around the release of a touch on paper, simulated once per size.
std::shared_ptr<std::vector<cv::Mat>> TouchFrames(cv::Size size, int count) {
  ThermalSceneSpec spec =
      ProtocolSequence(SimulatedUsers()[0], "paper", ProtocolAction::kTouch, 21);
  spec.mm_per_px = 2.0 * 160 / size.width;
  spec.image_size = size;
  const double release =
      spec.hand.t_enter + spec.hand.approach_s + spec.hand.descend_s + spec.hand.dwell_s;
  spec.frames = static_cast<int>((release + 0.3) * spec.fps);
  ThermalSceneSimulator sim(spec);
  auto frames = std::make_shared<std::vector<cv::Mat>>();
  cv::Mat f;
  double t;
  while (sim.Next(&f, &t))
    if (t > release + 0.3 - count / spec.fps) frames->push_back(f.clone());
  return frames;
}

}  // namespace

void RegisterThermalBenchmarks(const TouchDetectorParams& params, int repetitions) {
  for (const cv::Size size : {cv::Size(160, 120), cv::Size(640, 480)}) {
    const std::string suffix = "/" + std::to_string(size.width) + "x" + std::to_string(size.height);
    auto frames = std::make_shared<std::shared_ptr<std::vector<cv::Mat>>>();
    const auto lazy = [frames, size] {
      if (!*frames) *frames = TouchFrames(size, 24);
      return *frames;
    };
    benchmark::RegisterBenchmark(("touch_detector" + suffix).c_str(),
                                 [lazy, params, size](benchmark::State& state) {
                                   const auto f = lazy();
                                   TouchDetector detector(params, 2.0 * 160 / size.width);
                                   std::vector<TouchEvent> events;
                                   int64_t i = 0;
                                   for (auto _ : state) {
                                     detector.Process((*f)[i % f->size()], i / 96.0, i, &events);
                                     ++i;
                                   }
                                 })
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(repetitions)
        ->ReportAggregatesOnly(true);
    benchmark::RegisterBenchmark(("kurz_baseline" + suffix).c_str(),
                                 [lazy, size](benchmark::State& state) {
                                   const auto f = lazy();
                                   KurzDetector kurz({}, 2.0 * 160 / size.width);
                                   std::vector<ThermalBlob> blobs;
                                   size_t i = 0;
                                   for (auto _ : state) kurz.Detect((*f)[i++ % f->size()], &blobs);
                                 })
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(repetitions)
        ->ReportAggregatesOnly(true);
  }
}

}  // namespace handar
