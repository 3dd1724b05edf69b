// `make soak` / `make bench-live`: the live pipeline end to end on synthetic two-hand
// frames at 640x480: per frame the whole ArPipeline (skin, hands, pose, gesture, command
// mapper) plus the off-screen AR render and read-back, as the demo does. Reports the
// median per-frame time of the pipeline, of the render (draw) and of the read-back, and
// of all three together; and the process's memory sampled along the run: resident
// (RSS) and heap in use (mallinfo2), after a warm-up, at their peak and at the end.
// Frames come from the scene generator in memory (none stored on disk), each shown with
// its own time stamp so the trackers and filters run as on a live stream. The right hand
// does what a user does: by default it cycles through a zoom, rotate_y, a zoom and no
// command, --segment frames each, each zoom toward the model's own size (zoom_in while the
// model is no larger than it, zoom_out while larger), so it grows and shrinks as in use;
// --gesture NAME holds one gesture throughout instead (zoom_in: the model grows to
// commands.max_scale and fills the frame, the renderer's worst case). --cycle K distinct
// frames are rendered per gesture and shown in turn.
// Usage: live_soak [--frames N] [--cycle K] [--segment F] [--gesture NAME] [--seed S]
//                  [--config FILE] [--json]   (FILE: a config, e.g. its render and occlusion)
#include <malloc.h>
#include <time.h>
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
#include "app/json_out.h"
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

// Heap in use by malloc (all arenas), MB: unlike RSS it does not move with pages the
// allocator keeps or returns, so a leak shows as steady growth here.
double HeapMb() { return mallinfo2().uordblks / (1024.0 * 1024.0); }

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// CPU time of the whole process (every thread, llvmpipe's rasterisers included), ms: on a
// loaded machine the wall time of a frame mostly measures waiting for a core; this does not.
double ProcessCpuMs() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return now.tv_sec * 1e3 + now.tv_nsec * 1e-6;
}

struct SoakOptions {
  int64_t frames = 2000;
  int cycle = 20;
  int segment = 45;     // frames per gesture of the user cycle (1.5 s at 30 fps)
  std::string gesture;  // empty: the user cycle
  uint64_t seed = 5;
  std::string config;  // empty: the defaults
  bool json = false;
};

// The right hand's gestures, one segment each, in turn.
std::vector<std::string> Gestures(const SoakOptions& o) {
  if (!o.gesture.empty()) return {o.gesture};
  return {"zoom_in", "rotate_y", "zoom_out", "none"};
}

int Run(const SoakOptions& o) {
  const std::vector<std::string> gestures = Gestures(o);
  // One generator per gesture, same seed: frame i shows the same left hand and motion in
  // all of them, so segments continue each other.
  std::vector<std::vector<cv::Mat>> images(gestures.size(), std::vector<cv::Mat>(o.cycle));
  CameraIntrinsics k;
  double fps = 30;
  for (size_t g = 0; g < gestures.size(); ++g) {
    SynthParams params;
    params.sequence = "two-hands";
    params.gesture = gestures[g];
    SceneGenerator generator(params, o.seed);
    cv::Mat mask;
    FrameTruth truth;
    for (int i = 0; i < o.cycle; ++i) generator.Render(i, &images[g][i], &mask, &truth);
    k = generator.camera();
    fps = params.fps;
  }
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  camera.image_size = {k.width, k.height};

  const Config config = o.config.empty() ? Config() : LoadConfig(o.config);
  ArInputs inputs;
  inputs.widgets = "numpad";
  const auto pipeline = MakeArPipeline(inputs, config, camera, 2.0);
  const std::unique_ptr<RenderContext> context = CreateOsmesaContext(camera.image_size);
  ArView view(context.get(), camera, {DataPath("assets/models/teapot.glb")}, 90, config.render,
              config.occlusion);
  ViewOptions options;
  HudFigures hud;
  cv::Mat drawn;
  std::vector<double> pipeline_ms, render_ms, read_ms, total_ms, cpu_ms;
  for (auto* v : {&pipeline_ms, &render_ms, &read_ms, &total_ms, &cpu_ms})
    v->reserve(std::min<int64_t>(o.frames, 200000));
  const int64_t warmup = std::min<int64_t>(100, o.frames / 5);
  double rss_start = RssMb(), rss_peak = rss_start, heap_start = HeapMb(), heap_peak = heap_start;
  // Memory lines on stderr: ten along the run, at most one per 1000 frames.
  const int64_t report_every = std::max<int64_t>(1000, o.frames / 10);
  int64_t tracked = 0;
  double scale_sum = 0, scale_max = 0;
  Frame frame;
  const auto index_of = [&](const char* name) {
    return static_cast<size_t>(std::find(gestures.begin(), gestures.end(), name) - gestures.begin());
  };
  const size_t zoom_in = index_of("zoom_in"), zoom_out = index_of("zoom_out");
  size_t g = 0;
  for (int64_t i = 0; i < o.frames; ++i) {
    if (i % o.segment == 0) {
      g = static_cast<size_t>(i / o.segment) % gestures.size();
      // The user cycle's zoom segments: toward the model's own size.
      if (o.gesture.empty() && (g == zoom_in || g == zoom_out))
        g = pipeline->model_transform().scale <= 1.0 ? zoom_in : zoom_out;
    }
    frame.image = images[g][i % o.cycle];
    frame.t = i / fps;
    frame.index = i;
    const double cpu_began = ProcessCpuMs();
    const auto began = Clock::now();
    pipeline->Process(frame);
    const auto processed = Clock::now();
    view.Draw(frame.image, *pipeline, options, hud);
    const auto drawn_at = Clock::now();
    view.ReadColor(&drawn);
    const auto done = Clock::now();
    const double cpu_done = ProcessCpuMs();
    tracked += pipeline->pose().tracked();
    const double scale = pipeline->model_transform().scale;
    scale_sum += scale, scale_max = std::max(scale_max, scale);
    if (i >= warmup) {
      pipeline_ms.push_back(Ms(processed - began));
      render_ms.push_back(Ms(drawn_at - processed));
      read_ms.push_back(Ms(done - drawn_at));
      total_ms.push_back(Ms(done - began));
      cpu_ms.push_back(cpu_done - cpu_began);
    }
    if (i == warmup) rss_start = rss_peak = RssMb(), heap_start = heap_peak = HeapMb();
    if (i > warmup && i % 1000 == 0)
      rss_peak = std::max(rss_peak, RssMb()), heap_peak = std::max(heap_peak, HeapMb());
    if (!o.json && i > 0 && i % report_every == 0)
      std::fprintf(stderr, "%lld frames, RSS %.2f MB, heap %.3f MB\n", static_cast<long long>(i),
                   RssMb(), HeapMb());
  }
  const double rss_end = RssMb(), heap_end = HeapMb();
  rss_peak = std::max(rss_peak, rss_end), heap_peak = std::max(heap_peak, heap_end);
  const double mean_scale = scale_sum / static_cast<double>(o.frames);
  if (o.json) {
    std::printf(
        "{\"frames\":%lld,\"size\":[%d,%d],\"gestures\":\"%s\",\"tracked\":%lld,"
        "\"model_scale_mean\":%.3f,\"model_scale_max\":%.3f,\"pipeline_median_ms\":%.3f,"
        "\"render_median_ms\":%.3f,\"readback_median_ms\":%.3f,"
        "\"pipeline_render_median_ms\":%.3f,\"cpu_median_ms\":%.3f,\"rss_start_mb\":%.2f,\"rss_"
        "peak_mb\":%.2f,"
        "\"rss_end_mb\":%.2f,\"rss_growth_mb\":%.2f,\"heap_start_mb\":%.3f,"
        "\"heap_end_mb\":%.3f,\"heap_growth_mb\":%.3f}\n",
        static_cast<long long>(o.frames), k.width, k.height,
        o.gesture.empty() ? "cycle" : o.gesture.c_str(), static_cast<long long>(tracked),
        mean_scale, scale_max, Median(pipeline_ms), Median(render_ms), Median(read_ms),
        Median(total_ms), Median(cpu_ms), rss_start, rss_peak, rss_end, rss_end - rss_start,
        heap_start, heap_end, heap_end - heap_start);
  } else {
    std::printf(
        "frames %lld at %dx%d, right hand %s, tracked %lld, model scale mean %.2f max %.2f\n",
        static_cast<long long>(o.frames), k.width, k.height,
        o.gesture.empty() ? "cycling zoom, rotate_y, zoom, none" : o.gesture.c_str(),
        static_cast<long long>(tracked), mean_scale, scale_max);
    std::printf("median per frame: pipeline %.3f ms, render %.3f ms, read-back %.3f ms\n",
                Median(pipeline_ms), Median(render_ms), Median(read_ms));
    std::printf("pipeline + OSMesa render + read-back median %.3f ms (process CPU time %.3f ms)\n",
                Median(total_ms), Median(cpu_ms));
    std::printf("RSS start %.2f MB, peak %.2f MB, end %.2f MB, growth %.2f MB\n", rss_start,
                rss_peak, rss_end, rss_end - rss_start);
    std::printf("heap in use start %.3f MB, peak %.3f MB, end %.3f MB, growth %.3f MB\n",
                heap_start, heap_peak, heap_end, heap_end - heap_start);
  }
  return 0;
}

}  // namespace
}  // namespace handar

int main(int argc, char** argv) {
  handar::SoakOptions o;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--frames") && has_value)
      o.frames = std::atoll(argv[++i]);
    else if (!std::strcmp(argv[i], "--cycle") && has_value)
      o.cycle = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--segment") && has_value)
      o.segment = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--gesture") && has_value)
      o.gesture = argv[++i];
    else if (!std::strcmp(argv[i], "--seed") && has_value)
      o.seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--config") && has_value)
      o.config = argv[++i];
    else if (!std::strcmp(argv[i], "--json"))
      o.json = true;
    else {
      std::fprintf(stderr,
                   "usage: live_soak [--frames N] [--cycle K] [--segment F] [--gesture NAME] "
                   "[--seed S] [--config FILE] [--json]\n");
      return 2;
    }
  }
  if (o.frames < 1 || o.cycle < 1 || o.segment < 1) {
    std::fprintf(stderr, "live_soak: --frames, --cycle and --segment must be positive\n");
    return 2;
  }
  try {
    return handar::Run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "live_soak: error: %s\n", e.what());
    return 1;
  }
}
