#include "bench/render_bench.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/paths.h"
#include "render/renderer.h"

namespace handar {
namespace {

struct Model {
  const char* file;
  cv::Vec3d rvec, tvec;
  bool pose_every_frame;
};

void RenderFrame(benchmark::State& state, const Model& m) {
  const cv::Size size(640, 480);
  const std::unique_ptr<RenderContext> context = CreateOsmesaContext(size);
  Renderer renderer(context.get());
  renderer.SetCamera({600, 600, 319.5, 239.5, 640, 480}, 0.02, 20);
  const cv::Mat photo = cv::imread(DataPath("assets/backgrounds/building.jpg"));
  if (photo.empty()) {
    state.SkipWithError("assets/backgrounds/building.jpg missing");
    return;
  }
  cv::Mat background;
  cv::resize(photo, background, size);
  const GltfModel model = LoadGltf(DataPath(m.file));
  const auto gpu = renderer.Upload(model);
  ModelPose pose(model);
  const std::vector<std::string> index = {"index-finger-phalanx-proximal",
                                          "index-finger-phalanx-intermediate",
                                          "index-finger-phalanx-distal", "index-finger-tip"};
  cv::Mat frame;
  int frame_number = 0;
  const auto render = [&] {
    if (m.pose_every_frame) {
      const float bend = 0.5f + 0.4f * std::sin(0.1f * static_cast<float>(frame_number++));
      BendChain(index, {bend, bend, bend, 0.0f}, glm::vec3(0, 1, 0), &pose);
    }
    renderer.BeginFrame(background);
    renderer.DrawModel(*gpu, pose, PoseMatrix(m.rvec, m.tvec));
    renderer.EndFrame();
    renderer.ReadColor(&frame);
  };
  // Steady state: the first frames upload textures and let llvmpipe compile its
  // shader variants.
  for (int warm_up = 0; warm_up < 3; ++warm_up) render();
  for (auto _ : state) {
    render();
    benchmark::DoNotOptimize(frame.data);
  }
}

}  // namespace

void RegisterRenderBenchmarks(int repetitions) {
  static const Model kTeapot = {
      "assets/models/teapot.glb", {2.7, -0.55, 0.1}, {0, 0.03, 0.36}, false};
  static const Model kHand = {
      "assets/models/generic-hand-left.glb", {0, -M_PI / 2, 0}, {0, 0.03, 0.4}, true};
  for (const auto& [name, model] : {std::pair{"render_teapot/640x480", &kTeapot},
                                    std::pair{"render_skinned_hand/640x480", &kHand}}) {
    const Model* m = model;
    benchmark::RegisterBenchmark(name, [m](benchmark::State& state) { RenderFrame(state, *m); })
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(repetitions)
        ->ReportAggregatesOnly(true)
        ->MinTime(0.2);
  }
}

}  // namespace handar
