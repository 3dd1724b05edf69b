#include "bench/vision_bench.h"

#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/paths.h"
#include "synth/silhouette.h"
#include "vision/hand_features.h"

namespace handar {
namespace {

// A realistic frame: an open right hand (palm radius ~1/9 of the height) in skin tone
// with sensor noise over a real room photo.
cv::Mat BenchFrame(cv::Size size) {
  const cv::Mat background = cv::imread(DataPath("assets/backgrounds/building.jpg"));
  if (background.empty())
    throw std::runtime_error("bench: assets/backgrounds/building.jpg missing");
  SilhouetteSpec spec;
  spec.size = size;
  spec.palm_radius = size.height / 9.0;
  spec.palm_center = cv::Point2d(size.width * 0.45, size.height * 0.62);
  spec.rotation_deg = 12;
  cv::Mat mask;
  DrawHandSilhouette(spec, &mask);
  return PaintSkin(mask, background, cv::Scalar(105, 140, 196), 4.0, 7);
}

void Reference(benchmark::State& state, cv::Size size, const HandFeatureParams&) {
  const cv::Mat frame = BenchFrame(size);
  cv::Mat ycrcb;
  for (auto _ : state) {
    cv::cvtColor(frame, ycrcb, cv::COLOR_BGR2YCrCb);
    benchmark::DoNotOptimize(ycrcb.data);
  }
}

void Segmentation(benchmark::State& state, cv::Size size, const HandFeatureParams& params) {
  const cv::Mat frame = BenchFrame(size);
  SkinSegmenter segmenter(params.skin);
  cv::Mat mask;
  for (auto _ : state) {
    segmenter.Process(frame, &mask);
    benchmark::DoNotOptimize(mask.data);
  }
}

void HandFeatures(benchmark::State& state, cv::Size size, const HandFeatureParams& params) {
  const cv::Mat frame = BenchFrame(size);
  HandFeatureExtractor extractor(params);
  std::vector<Hand> hands;
  for (auto _ : state) {
    extractor.Process(frame, &hands);
    benchmark::DoNotOptimize(hands.data());
  }
  if (hands.empty() || hands[0].fingertips.size() != 5)
    state.SkipWithError("the bench frame's hand was not detected with five fingers");
}

}  // namespace

void RegisterVisionBenchmarks(const HandFeatureParams& params, int repetitions) {
  // One core: the targets are per-core figures, and OpenCV's worker threads would
  // otherwise spin on the second core.
  cv::setNumThreads(1);
  const std::pair<const char*, cv::Size> sizes[] = {{"640x480", {640, 480}},
                                                    {"1280x720", {1280, 720}}};
  for (const auto& [name, size] : sizes) {
    const cv::Size s = size;
    for (auto [stage, fn] : {std::pair{"reference_cvtcolor", &Reference},
                             std::pair{"skin_segmentation", &Segmentation},
                             std::pair{"hand_features", &HandFeatures}}) {
      benchmark::RegisterBenchmark((std::string(stage) + "/" + name).c_str(),
                                   [fn, s, params](benchmark::State& st) { fn(st, s, params); })
          ->Unit(benchmark::kMillisecond)
          ->Repetitions(repetitions)
          ->ReportAggregatesOnly(true)
          ->MinTime(0.2);
    }
  }
}

}  // namespace handar
