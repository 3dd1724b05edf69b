// `make soak` / `make bench-live`: the live pipeline end to end on synthetic two-hand
// frames at 640x480: per frame the whole ArPipeline (skin, hands, pose, gesture, command
// mapper) plus the off-screen AR render and read-back, as the demo does. Reports the
// median per-frame time of the pipeline and of pipeline + render, and the process's
// resident memory (RSS) sampled along the run: after a warm-up, its peak and at the end.
// Frames come from the scene generator in memory, a cycle of --cycle distinct frames
// rendered at start (none stored on disk), each shown with its own time stamp so the
// trackers and filters run as on a live stream.
// Usage: live_soak [--frames N] [--cycle K] [--seed S] [--json]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "app/ar_session.h"
#include "app/ar_view.h"
#include "core/paths.h"
#include "render/render_context.h"
#include "synth/scene_generator.h"

namespace handar {
namespace {

using Clock = std::chrono::steady_clock;

double RssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

int Run(int64_t frames, int cycle, uint64_t seed, bool json) {
  SynthParams params;
  params.sequence = "two-hands";
  params.gesture = "zoom_in";
  SceneGenerator generator(params, seed);
  std::vector<cv::Mat> images(cycle);
  cv::Mat mask;
  FrameTruth truth;
  for (int i = 0; i < cycle; ++i) generator.Render(i, &images[i], &mask, &truth);
  const CameraIntrinsics& k = generator.camera();
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  camera.image_size = {k.width, k.height};

  Config config;
  ArInputs inputs;
  inputs.widgets = "numpad";
  const auto pipeline = MakeArPipeline(inputs, config, camera, 2.0);
  const std::unique_ptr<RenderContext> context = CreateOsmesaContext(camera.image_size);
  ArView view(context.get(), camera, {DataPath("assets/models/teapot.glb")}, 90);
  ViewOptions options;
  HudFigures hud;
  cv::Mat drawn;
  std::vector<double> pipeline_ms, total_ms;
  pipeline_ms.reserve(std::min<int64_t>(frames, 200000));
  total_ms.reserve(std::min<int64_t>(frames, 200000));
  const int64_t warmup = std::min<int64_t>(100, frames / 5);
  double rss_start = RssMb(), rss_peak = rss_start;
  int64_t tracked = 0;
  Frame frame;
  for (int64_t i = 0; i < frames; ++i) {
    frame.image = images[i % cycle];
    frame.t = i / params.fps;
    frame.index = i;
    const auto began = Clock::now();
    pipeline->Process(frame);
    const auto processed = Clock::now();
    view.Draw(frame.image, *pipeline, options, hud);
    view.ReadColor(&drawn);
    const auto done = Clock::now();
    tracked += pipeline->pose().tracked;
    if (i >= warmup) {
      pipeline_ms.push_back(std::chrono::duration<double, std::milli>(processed - began).count());
      total_ms.push_back(std::chrono::duration<double, std::milli>(done - began).count());
    }
    if (i == warmup) rss_start = rss_peak = RssMb();
    if (i > warmup && i % 1000 == 0) rss_peak = std::max(rss_peak, RssMb());
    if (!json && i > 0 && i % 10000 == 0)
      std::fprintf(stderr, "%lld frames, RSS %.1f MB\n", static_cast<long long>(i), RssMb());
  }
  const double rss_end = RssMb();
  rss_peak = std::max(rss_peak, rss_end);
  if (json) {
    std::printf(
        "{\"frames\":%lld,\"size\":[%d,%d],\"tracked\":%lld,\"pipeline_median_ms\":%.3f,"
        "\"pipeline_render_median_ms\":%.3f,\"rss_start_mb\":%.2f,\"rss_peak_mb\":%.2f,"
        "\"rss_end_mb\":%.2f,\"rss_growth_mb\":%.2f}\n",
        static_cast<long long>(frames), k.width, k.height, static_cast<long long>(tracked),
        Median(pipeline_ms), Median(total_ms), rss_start, rss_peak, rss_end, rss_end - rss_start);
  } else {
    std::printf("frames %lld at %dx%d, tracked %lld\n", static_cast<long long>(frames), k.width,
                k.height, static_cast<long long>(tracked));
    std::printf("pipeline median %.3f ms, pipeline + OSMesa render median %.3f ms\n",
                Median(pipeline_ms), Median(total_ms));
    std::printf("RSS start %.2f MB, peak %.2f MB, end %.2f MB, growth %.2f MB\n", rss_start,
                rss_peak, rss_end, rss_end - rss_start);
  }
  return 0;
}

}  // namespace
}  // namespace handar

int main(int argc, char** argv) {
  int64_t frames = 2000;
  int cycle = 60;
  uint64_t seed = 5;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--frames") && has_value) frames = std::atoll(argv[++i]);
    else if (!std::strcmp(argv[i], "--cycle") && has_value) cycle = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && has_value) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--json")) json = true;
    else {
      std::fprintf(stderr, "usage: live_soak [--frames N] [--cycle K] [--seed S] [--json]\n");
      return 2;
    }
  }
  if (frames < 1 || cycle < 1) {
    std::fprintf(stderr, "live_soak: --frames and --cycle must be positive\n");
    return 2;
  }
  try {
    return handar::Run(frames, cycle, seed, json);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "live_soak: error: %s\n", e.what());
    return 1;
  }
}
