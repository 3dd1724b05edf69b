#include "app/live_loop.h"

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <thread>

#include "app/ar_view.h"
#include "app/live_recording.h"
#include "core/errors.h"
#include "core/paths.h"
#include "io/camera_source.h"
#include "io/capture_params.h"
#include "io/open_frame_source.h"
#include "io/thermal_sequence.h"
#include "render/render_context.h"

namespace handar {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Thermal frames from a live camera: read on a thread of their own, queued (a few at
// most: older ones are dropped) and handed out by time. The queue is a ring of frames
// whose buffers are reused (a frame handed out swaps buffers with the caller's), so the
// steady state copies each frame once and allocates nothing.
class LiveThermalFeed : public ThermalFeed {
 public:
  explicit LiveThermalFeed(std::unique_ptr<FrameSource> source)
      : source_(std::move(source)), thread_([this] { Capture(); }) {}
  ~LiveThermalFeed() override {
    source_->RequestStop();
    thread_.join();
  }
  bool Next(double up_to_t, Frame* frame) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queued_ == 0 || ring_[first_].t > up_to_t) return false;
    std::swap(*frame, ring_[first_]);
    first_ = (first_ + 1) % kMaxQueued;
    --queued_;
    return true;
  }

 private:
  static constexpr size_t kMaxQueued = 16;
  void Capture() {
    try {
      Frame frame;
      while (source_->Read(frame)) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (queued_ == kMaxQueued) first_ = (first_ + 1) % kMaxQueued, --queued_;
        // A copy: the source may hand out a buffer it reuses for the next frame.
        Frame& slot = ring_[(first_ + queued_) % kMaxQueued];
        frame.image.copyTo(slot.image);
        slot.t = frame.t;
        slot.index = frame.index;
        ++queued_;
      }
    } catch (const std::exception& e) {
      std::cerr << "handar: thermal camera stopped: " << e.what() << "\n";
    }
  }
  std::unique_ptr<FrameSource> source_;
  std::mutex mutex_;
  std::array<Frame, kMaxQueued> ring_;
  size_t first_ = 0, queued_ = 0;
  std::thread thread_;
};

std::unique_ptr<ThermalFeed> OpenThermalFeed(const std::string& spec, double* mm_per_px) {
  if (spec.empty()) return nullptr;
  if (fs::is_directory(spec)) {
    auto sequence = std::make_unique<ThermalSequenceSource>(spec);
    *mm_per_px = sequence->meta().mm_per_px.value_or(*mm_per_px);
    return std::make_unique<RecordedThermalFeed>(std::move(sequence));
  }
  return std::make_unique<LiveThermalFeed>(OpenThermalCamera(spec));
}

struct KeyState {
  ViewOptions view;
  bool quit = false;
  int screenshots = 0;
  std::string note;
};

// One key of the bindings in live_loop.h.
void HandleKey(int key, const LiveOptions& options, const cv::Mat& drawn, ArPipeline* pipeline,
               ArView* view, LiveGestureRecording* recording, KeyState* state) {
  switch (key) {
    case 'm':
      state->view.mask = !state->view.mask;
      break;
    case 'c':
      state->view.contour = !state->view.contour;
      break;
    case 'f':
      state->view.fingertips = !state->view.fingertips;
      break;
    case 'a':
      state->view.axes = !state->view.axes;
      break;
    case 'h':
      state->view.hud = !state->view.hud;
      break;
    case 'n':
      view->NextModel();
      state->note = "model: " + view->model_name();
      break;
    case 'r':
      pipeline->ResetModel();
      state->note = "model reset";
      break;
    case 's': {
      char name[40];
      std::snprintf(name, sizeof name, "screenshot-%03d.png", ++state->screenshots);
      const std::string path = (fs::path(options.out) / name).string();
      fs::create_directories(options.out);
      state->note = cv::imwrite(path, drawn) ? "saved " + path : "cannot write " + path;
      std::cerr << "handar: " << state->note << "\n";
      break;
    }
    case 't':
      recording->Start(pipeline->frame_t());
      break;
    case 'q':
    case 27:
      state->quit = true;
      break;
    default:
      break;
  }
}

// Templates recorded live: into the user's store (written at once) and the classifier.
// A store that cannot take them (unreadable, another template size) is said on a line and
// left as it was; the templates still join the classifier for this run.
void SaveRecorded(const std::vector<GestureTemplate>& made, const std::string& dir,
                  ArPipeline* pipeline) {
  pipeline->AddTemplates(made);
  try {
    TemplateStore store = TemplateStore::LoadOrEmpty(dir, pipeline->template_params());
    std::string files;
    for (const GestureTemplate& t : made) files += " " + store.Add(t);
    std::cerr << "handar: " << made.size() << " template(s) of " << made.front().name << " -> "
              << dir << ":" << files << "\n";
  } catch (const Error& e) {
    std::cerr << "handar: the recorded " << made.front().name << " is not saved: " << e.what()
              << "\n";
  }
}

}  // namespace

bool HasDisplay() {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  return (display && *display) || (wayland && *wayland);
}

std::vector<std::pair<int64_t, int>> ParseKeyScript(const std::string& script) {
  std::vector<std::pair<int64_t, int>> keys;
  std::istringstream in(script);
  for (std::string item; std::getline(in, item, ',');) {
    const size_t colon = item.find(':');
    int64_t frame = -1;
    try {
      if (colon != std::string::npos) frame = std::stoll(item.substr(0, colon));
    } catch (const std::exception&) {
      frame = -1;
    }
    const std::string key = colon == std::string::npos ? "" : item.substr(colon + 1);
    if (frame < 0 || (key.size() != 1 && key != "esc"))
      throw InputError("--script: expected FRAME:KEY,... (e.g. 30:m,90:q), got '" + item + "'");
    keys.emplace_back(frame, key == "esc" ? 27 : key[0]);
  }
  return keys;
}

std::string FindCamera() {
  for (const std::string& path : ListVideoDeviceNodes("/dev")) {
    try {
      const std::unique_ptr<V4l2Device> device = OpenV4l2Device(path);
      CheckCaptureDevice(QueryDevice(*device));
      return path;
    } catch (const Error&) {
    }
  }
  return {};
}

ReplayOutcome RunLive(const LiveOptions& options, const Config& config) {
  SourceOptions source_options;
  source_options.camera = ToCameraOptions(config.camera);
  const std::unique_ptr<FrameSource> camera = OpenFrameSource(options.camera, source_options);
  std::cerr << "handar: " << camera->Describe() << "\n";
  const bool is_camera = !CameraPathOfSpec(options.camera).empty();
  Frame frame;
  if (!camera->Read(frame))
    throw InputError(camera->Name() + ": no frame" +
                     (camera->EndReason().empty() ? "" : " (" + camera->EndReason() + ")"));
  double mm_per_px = 2.0;
  const std::unique_ptr<ThermalFeed> thermal = OpenThermalFeed(options.thermal, &mm_per_px);
  const CameraModel model = CameraForFrames(options.inputs.intrinsics, frame.image.size());
  const auto pipeline = MakeArPipeline(options.inputs, config, model, mm_per_px);
  pipeline->SetThermal(thermal.get());

  const bool window = !options.headless && HasDisplay();
  const std::unique_ptr<RenderContext> context = window
                                                     ? CreateGlfwContext(model.image_size, "handar")
                                                     : CreateOsmesaContext(model.image_size);
  std::vector<std::string> models = options.inputs.models;
  if (models.empty())
    for (const char* m : {"assets/models/teapot.glb", "assets/models/generic-hand-right.glb"})
      models.push_back(DataPath(m));
  ArView view(context.get(), model, models, options.inputs.model_size_mm, config.render,
              config.occlusion);

  ReplayOutcome outcome;
  EventFanout events;
  cv::VideoWriter writer;
  std::string partial;
  if (options.record) {
    fs::create_directories(options.out);
    outcome.video = (fs::path(options.out) / options.video_name).string();
    outcome.events = (fs::path(options.out) / "events.jsonl").string();
    partial = outcome.video + ".partial.mp4";
    events.Add(OpenEventSink(outcome.events));
    if (!writer.open(partial, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30, model.image_size))
      throw RuntimeFailure(partial + ": cannot open an MP4 writer");
  }
  if (!options.inputs.events.empty()) events.Add(OpenEventSink(options.inputs.events));

  std::cerr << "handar: " << GestureStoreNote(options.inputs) << "\n";
  LiveRecordingParams recording_params;
  recording_params.name = options.record_name;
  recording_params.countdown_s = options.record_countdown_s;
  LiveGestureRecording recording(recording_params);
  if (options.record_at_start) recording.Start(frame.t);
  const auto script = ParseKeyScript(options.script);
  size_t next_scripted = 0;
  KeyState state;
  HudFigures hud;
  std::vector<int> keys;
  cv::Mat drawn;
  const auto run_start = Clock::now();
  auto last_frame = Clock::now();
  const auto finish = [&] {
    if (writer.isOpened()) {
      writer.release();
      if (outcome.counts.frames > 0) fs::rename(partial, outcome.video);
    }
    events.Close();
  };
  try {
    do {
      const auto began = Clock::now();
      pipeline->Process(frame);
      hud.processing_ms = MsSince(began);
      const std::vector<GestureTemplate> made =
          recording.Process(*pipeline, frame.image.size(), frame.t);
      if (!made.empty()) SaveRecorded(made, options.record_dir, pipeline.get());
      hud.recording = recording.status();
      recording.DrawThumbnail(&frame.image);
      view.Draw(frame.image, *pipeline, state.view, hud);
      view.ReadColor(&drawn);
      context->Present();
      // Capture → display: the camera's timestamps are on the monotonic clock.
      const double now = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
      hud.latency_ms = is_camera ? (now - frame.t) * 1000 : MsSince(began);
      const double interval_ms = MsSince(last_frame);
      last_frame = Clock::now();
      hud.fps = interval_ms > 0 ? 0.9 * hud.fps + 0.1 * (1000 / interval_ms) : hud.fps;
      if (writer.isOpened()) writer.write(drawn);
      WriteFrameEvents(*pipeline, frame, &events, &outcome.counts);
      context->TakeKeys(&keys);
      while (next_scripted < script.size() && script[next_scripted].first <= outcome.counts.frames)
        keys.push_back(script[next_scripted++].second);
      for (int key : keys)
        HandleKey(key, options, drawn, pipeline.get(), &view, &recording, &state);
      hud.note = state.note;
      if (state.quit || !context->IsOpen()) break;
      if (options.max_frames > 0 && outcome.counts.frames >= options.max_frames) break;
    } while (camera->Read(frame));
  } catch (...) {
    finish();
    throw;
  }
  finish();
  outcome.thermal_frames = pipeline->thermal_frames();
  outcome.end_reason = camera->EndReason();
  const double seconds = MsSince(run_start) / 1000;
  std::fprintf(stderr, "handar: %lld frames in %.1f s (%.1f fps)%s%s\n",
               static_cast<long long>(outcome.counts.frames), seconds,
               seconds > 0 ? outcome.counts.frames / seconds : 0.0,
               state.quit ? ", quit by key" : "", window ? "" : ", off-screen");
  return outcome;
}

}  // namespace handar
