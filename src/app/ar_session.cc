#include "app/ar_session.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/videoio.hpp>

#include "app/ar_view.h"
#include "app/cli_common.h"
#include "app/surface_file.h"
#include "core/paths.h"
#include "io/image_folder_source.h"
#include "io/video_capture_source.h"
#include "render/render_context.h"
#include "vision/camera_model.h"
#include "vision/hand_model.h"

namespace handar {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Frames a recording holds, when it says (0 otherwise), and its frame rate.
int64_t FrameCountOf(const FrameSource& source, double* fps) {
  *fps = 30;
  if (const auto* folder = dynamic_cast<const ImageFolderSource*>(&source))
    return static_cast<int64_t>(folder->files().size());
  if (const auto* video = dynamic_cast<const VideoFileSource*>(&source)) {
    *fps = video->fps();
    return video->frame_count();
  }
  return 0;
}

void ShowProgress(int64_t done, int64_t total, double seconds) {
  const double fps = seconds > 0 ? done / seconds : 0;
  if (total <= 0) {
    std::fprintf(stderr, "\r%lld frames  %.1f fps", static_cast<long long>(done), fps);
    return;
  }
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(std::min<int64_t>(done, total) * kWidth / total);
  const double eta = fps > 0 ? std::max<int64_t>(total - done, 0) / fps : 0;
  std::fprintf(stderr, "\r[%s%s] %3d%%  %lld/%lld  %.1f fps  ETA %.0f s ",
               std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
               static_cast<int>(100 * std::min<int64_t>(done, total) / total),
               static_cast<long long>(done), static_cast<long long>(total), fps, eta);
  std::fflush(stderr);
}

}  // namespace

void AddArInputOptions(CLI::App* command, ArInputs* inputs) {
  command->add_option("--intrinsics", inputs->intrinsics,
                      "camera file (calibrate-camera); default: a nominal 60-degree camera");
  AddHandModelOption(command, &inputs->hand_model);
  command->add_option("--templates", inputs->templates, "gesture template store (default templates/)");
  command->add_option("--widgets", inputs->widgets,
                      "widget layout file, or 'numpad' for the default number pad");
  command->add_option("--surface", inputs->surface,
                      "surface file (locate-surface): touches mapped into it, widgets drawn on it");
  command->add_option("--model", inputs->models, "glTF model(s) to stand on the hand (default: the teapot)");
  command->add_option("--model-size-mm", inputs->model_size_mm, "largest side of the model, mm")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--events", inputs->events,
                      "also send events to '-' (stdout), a file or udp://127.0.0.1:PORT");
}

CameraModel CameraForFrames(const std::string& intrinsics, cv::Size frame_size) {
  if (!intrinsics.empty()) {
    CameraModel camera = ReadCameraModel(intrinsics);
    CheckFrameSize(camera, frame_size, "the first frame");
    return camera;
  }
  std::cerr << "handar: no --intrinsics: assuming a 60-degree camera (poses are approximate; "
               "calibrate-camera makes a camera file)\n";
  CameraModel camera;
  const double f = frame_size.width / 2.0 / std::tan(30.0 * CV_PI / 180);
  camera.camera_matrix = cv::Matx33d(f, 0, frame_size.width / 2.0, 0, f, frame_size.height / 2.0,
                                     0, 0, 1);
  camera.image_size = frame_size;
  return camera;
}

std::string GestureStoreNote(const ArInputs& inputs) {
  const std::string store =
      inputs.templates.empty() ? "the shipped store " + DataPath("templates") : inputs.templates;
  return "gestures from " + store +
         "; to record your own, press t in `handar run` (or start it with --record-gesture "
         "NAME) and pass --templates my-templates";
}

std::unique_ptr<ArPipeline> MakeArPipeline(const ArInputs& inputs, const Config& config,
                                           const CameraModel& camera, double thermal_mm_per_px) {
  const HandModel hand_model =
      LoadHandModel(inputs.hand_model.empty() ? DataPath("assets/hand_model/default.json")
                                              : inputs.hand_model);
  const TemplateStore store =
      TemplateStore::Load(inputs.templates.empty() ? DataPath("templates") : inputs.templates);
  auto pipeline =
      std::make_unique<ArPipeline>(config, hand_model, camera, store, thermal_mm_per_px);
  if (inputs.widgets == "numpad")
    pipeline->SetWidgets(DefaultNumpad());
  else if (!inputs.widgets.empty())
    pipeline->SetWidgets(LoadWidgetLayout(inputs.widgets));
  if (!inputs.surface.empty()) pipeline->SetSurface(LoadSurface(inputs.surface));
  return pipeline;
}

void CheckThermalOverlap(const ThermalSequenceSource& thermal, const std::string& video_name,
                         double video_first, double video_last) {
  const std::vector<double>& times = thermal.times();
  if (times.empty()) return;
  if (times.back() < video_first || times.front() > video_last) {
    char text[200];
    std::snprintf(text, sizeof text,
                  ": thermal timestamps %.3f-%.3f s do not overlap the video's %.3f-%.3f s (%s)",
                  times.front(), times.back(), video_first, video_last, video_name.c_str());
    throw InputError(thermal.Name() + text);
  }
}

ReplayOutcome RunReplayLoop(FrameSource& source, const std::string& thermal_dir,
                            const ArInputs& inputs, const Config& config,
                            const std::string& out_dir, const std::string& video_name) {
  Frame frame;
  if (!source.Read(frame)) throw InputError(source.Name() + ": no frames");
  double fps = 30;
  const int64_t total = FrameCountOf(source, &fps);

  std::unique_ptr<RecordedThermalFeed> thermal;
  double mm_per_px = 2.0;
  if (!thermal_dir.empty()) {
    auto sequence = std::make_unique<ThermalSequenceSource>(thermal_dir);
    mm_per_px = sequence->meta().mm_per_px.value_or(mm_per_px);
    if (total > 0) CheckThermalOverlap(*sequence, source.Name(), frame.t, frame.t + (total - 1) / fps);
    thermal = std::make_unique<RecordedThermalFeed>(std::move(sequence));
  }
  const CameraModel camera = CameraForFrames(inputs.intrinsics, frame.image.size());
  auto pipeline = MakeArPipeline(inputs, config, camera, mm_per_px);
  pipeline->SetThermal(thermal.get());
  const std::unique_ptr<RenderContext> context = CreateOsmesaContext(camera.image_size);
  std::vector<std::string> models = inputs.models;
  if (models.empty()) models.push_back(DataPath("assets/models/teapot.glb"));
  ArView view(context.get(), camera, models, inputs.model_size_mm, config.render,
              config.occlusion);

  fs::create_directories(out_dir);
  ReplayOutcome outcome;
  outcome.video = (fs::path(out_dir) / video_name).string();
  outcome.events = (fs::path(out_dir) / "events.jsonl").string();
  const std::string partial = outcome.video + ".partial.mp4";
  EventFanout events;
  events.Add(OpenEventSink(outcome.events));
  if (!inputs.events.empty()) events.Add(OpenEventSink(inputs.events));

  cv::VideoWriter writer;
  if (!writer.open(partial, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, camera.image_size))
    throw RuntimeFailure(partial + ": cannot open an MP4 writer");
  const bool progress = isatty(STDERR_FILENO) != 0;
  const auto start = Clock::now();
  const double first_t = frame.t;
  double last_t = frame.t;
  ViewOptions view_options;
  HudFigures hud;
  cv::Mat drawn;
  const auto finish = [&] {
    writer.release();
    if (outcome.counts.frames > 0) fs::rename(partial, outcome.video);
    else fs::remove(partial);
    events.Close();
    if (progress) std::fputc('\n', stderr);
  };
  try {
    do {
      const auto began = Clock::now();
      pipeline->Process(frame);
      hud.processing_ms = std::chrono::duration<double, std::milli>(Clock::now() - began).count();
      hud.fps = fps;
      view.Draw(frame.image, *pipeline, view_options, hud);
      view.ReadColor(&drawn);
      writer.write(drawn);
      WriteFrameEvents(*pipeline, frame, &events, &outcome.counts);
      last_t = frame.t;
      if (progress && (outcome.counts.frames % 5 == 0 || outcome.counts.frames == total))
        ShowProgress(outcome.counts.frames, total,
                     std::chrono::duration<double>(Clock::now() - start).count());
    } while (source.Read(frame));
  } catch (...) {
    finish();
    throw;
  }
  finish();
  outcome.thermal_frames = pipeline->thermal_frames();
  outcome.end_reason = source.EndReason();
  if (thermal && outcome.thermal_frames == 0 && !thermal->first_t()) {
    throw InputError(thermal_dir + ": no thermal frame could be read");
  }
  if (thermal && outcome.thermal_frames == 0) {
    char text[160];
    std::snprintf(text, sizeof text,
                  ": thermal timestamps (from %.3f s) do not overlap the video's %.3f-%.3f s",
                  *thermal->first_t(), first_t, last_t);
    throw InputError(thermal_dir + text);
  }
  return outcome;
}

}  // namespace handar

namespace handar {

void PrintReplaySummary(const ReplayOutcome& outcome, std::ostream& out) {
  const EventCounts& c = outcome.counts;
  const auto list = [](const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& name : names) text += (text.empty() ? "" : " ") + name;
    return text.empty() ? std::string() : " (" + text + ")";
  };
  char tracked[64], held[64];
  std::snprintf(tracked, sizeof tracked, "%.1f %%",
                c.frames > 0 ? 100.0 * c.tracked / c.frames : 0.0);
  std::snprintf(held, sizeof held, "%.1f %%", c.frames > 0 ? 100.0 * c.held / c.frames : 0.0);
  out << "frames: " << c.frames << "\n"
      << "tracked: " << c.tracked << " (" << tracked << ")\n"
      << "held: " << c.held << " (" << held << ")\n"
      << "gestures: " << c.gestures << list(c.gesture_names) << "\n"
      << "touches: " << c.touches << "\n"
      << "presses: " << c.presses << list(c.press_widgets) << "\n"
      << "video: " << outcome.video << "\n"
      << "events: " << outcome.events << "\n";
}

void ThrowIfEndedEarly(const ReplayOutcome& outcome, const std::string& input) {
  if (outcome.end_reason.empty()) return;
  throw InputError(input + ": " + outcome.end_reason + "; " + outcome.video + " and " +
                   outcome.events + " hold the " + std::to_string(outcome.counts.frames) +
                   " frames read");
}

}  // namespace handar
