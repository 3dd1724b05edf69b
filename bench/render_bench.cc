#include "bench/render_bench.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/hand_occluder.h"
#include "core/paths.h"
#include "render/renderer.h"

namespace handar {
namespace {

struct Model {
  const char* file;
  cv::Vec3d rvec, tvec;  // metres
  bool pose_every_frame;
};

// What the AR view adds to a frame: the hands hiding the model, its contact shadow,
// multisampling.
struct Features {
  bool occlusion = false, shadow = false;
  int msaa = 0;
};

// A round hand region around `centre` (px), its palm the same disc.
Hand DiscHand(cv::Point centre, int radius) {
  Hand h;
  cv::ellipse2Poly(centre, {radius, radius}, 0, 0, 360, 5, h.contour);
  h.bbox = cv::boundingRect(h.contour);
  h.palm_center = centre;
  h.palm_radius = static_cast<float>(radius);
  h.wrist_direction = {0, 1};
  return h;
}

void RenderFrame(benchmark::State& state, const Model& m, const Features& f = Features()) {
  const cv::Size size(640, 480);
  const std::unique_ptr<RenderContext> context = CreateOsmesaContext(size);
  RendererOptions options;
  options.msaa_samples = f.msaa;
  Renderer renderer(context.get(), options);
  // Millimetres, as the AR view draws.
  renderer.SetCamera({600, 600, 319.5, 239.5, 640, 480}, 20, 20000);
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
  const cv::Matx44d place = PoseMatrix(m.rvec, m.tvec * 1000, 1000);
  // The marker hand under the model, on a palm plane facing the camera behind it, and a
  // second hand in front covering part of the model: the occluder is built every frame.
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  camera.image_size = size;
  HandOccluder occluder(HandOccluderParams(), MakePalmRelief(HandSide::kLeft));
  const std::vector<Hand> hands = {DiscHand({320, 300}, 90), DiscHand({430, 230}, 110)};
  const HandOccluder::Plane plane{cv::Vec3d(M_PI, 0, 0), cv::Vec3d(0, 40, m.tvec[2] * 1000 + 60),
                                  22, true};  // a palm behind the model, facing the camera
  const auto render = [&] {
    if (m.pose_every_frame) {
      const float bend = 0.5f + 0.4f * std::sin(0.1f * static_cast<float>(frame_number++));
      BendChain(index, {bend, bend, bend, 0.0f}, glm::vec3(0, 1, 0), &pose);
    }
    renderer.BeginFrame(background);
    if (f.occlusion) {
      occluder.Build(hands, &hands[0], plane, camera);
      renderer.SetOccluder(occluder.depth(), occluder.coverage());
    }
    if (f.shadow) renderer.DrawContactShadow(*gpu, pose, place, 0.5f);
    renderer.DrawModel(*gpu, pose, place);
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
  // Standing, seen from above and in front, as on a palm facing the camera.
  static const Model kUpright = {"assets/models/teapot.glb", {-2.3, 0, 0}, {0, 0.02, 0.4}, false};
  static const Model kHand = {
      "assets/models/generic-hand-left.glb", {0, -M_PI / 2, 0}, {0, 0.03, 0.4}, true};
  Features occlusion, shadow, msaa, all;
  occlusion.occlusion = all.occlusion = true;
  shadow.shadow = all.shadow = true;
  msaa.msaa = all.msaa = 4;
  struct Case {
    const char* name;
    const Model* model;
    Features features;
  };
  // Today's frame, each addition alone, and all of them (the AR view's default), side by
  // side in one run.
  const Case cases[] = {{"render_teapot/640x480", &kTeapot, {}},
                        {"render_skinned_hand/640x480", &kHand, {}},
                        {"render_upright/640x480", &kUpright, {}},
                        {"render_upright_occluded/640x480", &kUpright, occlusion},
                        {"render_upright_shadow/640x480", &kUpright, shadow},
                        {"render_upright_msaa4/640x480", &kUpright, msaa},
                        {"render_upright_all/640x480", &kUpright, all}};
  for (const Case& c : cases) {
    const Model* m = c.model;
    const Features f = c.features;
    benchmark::RegisterBenchmark(c.name,
                                 [m, f](benchmark::State& state) { RenderFrame(state, *m, f); })
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(repetitions)
        ->ReportAggregatesOnly(true)
        ->MinTime(0.2);
  }
}

}  // namespace handar
