// `handar record-templates`: a gesture template averaged from photos of a hand or from
// frames of a camera, video file or image folder (the same OpenFrameSource path), added
// to a template store. Frames whose segmentation is poor are skipped with the reason.
#include <cmath>
#include <iostream>

#include "app/cli_common.h"
#include "app/mask_preview.h"
#include "gesture/template_store.h"
#include "io/image_io.h"
#include "io/open_frame_source.h"

namespace handar {
namespace {

struct RecordOptions {
  std::string name, out, camera;
  std::vector<std::string> images;
  int frames = 0;
  double countdown_s = 3;
  bool window = true;
};

// Photos: each checked and averaged.
void RecordImages(const RecordOptions& options, HandFeatureExtractor* extractor,
                  HandNormalizer* normalizer, TemplateAverager* averager) {
  std::vector<Hand> hands;
  GestureInput input;
  for (const std::string& path : options.images) {
    const cv::Mat image = LoadBgrImage(path);
    extractor->Process(image, &hands);
    if (const auto why = MakeGestureInput(hands, image, normalizer, &input)) {
      std::cerr << "handar: skipping " << path << ": " << *why << "\n";
      continue;
    }
    averager->Add(input);
  }
}

// A frame source: a countdown (by frame time), then frames until `frames` usable ones,
// each shown with its mask; a poor one is said once when the reason changes.
void RecordSource(const RecordOptions& options, const Config& config,
                  HandFeatureExtractor* extractor, HandNormalizer* normalizer,
                  TemplateAverager* averager) {
  SourceOptions source_options;
  source_options.camera = ToCameraOptions(config.camera);
  const auto source = OpenFrameSource(options.camera, source_options);
  std::cerr << "handar: recording '" << options.name << "' from " << source->Describe() << "\n";
  MaskPreview preview("record-templates " + options.name, options.window);
  std::vector<Hand> hands;
  GestureInput input;
  Frame frame;
  double start = NAN;
  int announced = -1, skipped = 0;
  std::string last_reason;
  while (averager->frames() < options.frames && preview.IsOpen() && source->Read(frame)) {
    if (std::isnan(start)) start = frame.t;
    extractor->Process(frame.image, &hands);
    const double left = options.countdown_s - (frame.t - start);
    if (left > 0) {
      const int second = static_cast<int>(std::ceil(left));
      if (second != announced)
        std::cerr << "handar: show '" << options.name << "' in " << second << "...\n";
      announced = second;
      preview.Show(frame.image, extractor->mask(), "get ready: " + std::to_string(second), frame.t);
      continue;
    }
    const auto why = MakeGestureInput(hands, frame.image, normalizer, &input);
    if (why) {
      ++skipped;
      if (*why != last_reason)
        std::cerr << "handar: skipping frame " << frame.index << ": " << *why << "\n";
      last_reason = *why;
    } else {
      averager->Add(input);
      last_reason.clear();
    }
    preview.Show(frame.image, extractor->mask(),
                 std::to_string(averager->frames()) + "/" + std::to_string(options.frames) +
                     " frames" + (why ? " (skipped: " + *why + ")" : ""),
                 frame.t);
  }
  if (averager->frames() < options.frames) {
    const std::string end = source->EndReason();
    std::cerr << "handar: " << source->Name()
              << (preview.IsOpen() ? " ended" + (end.empty() ? "" : " (" + end + ")")
                                   : std::string(" window closed"))
              << " after " << averager->frames() << " of " << options.frames << " usable frames\n";
  }
  if (skipped) std::cerr << "handar: " << skipped << " frame(s) skipped\n";
}

int RunRecord(const RecordOptions& options, const Config& config) {
  if (options.images.empty() == options.camera.empty())
    throw InputError("record-templates: give either --images or --camera");
  if (!options.camera.empty() && options.frames < 1)
    throw InputError("record-templates: --camera needs --frames N (N >= 1)");
  TemplateStore store = TemplateStore::LoadOrEmpty(options.out, config.hand_template);
  HandFeatureExtractor extractor(config.features);
  HandNormalizer normalizer(store.params());
  TemplateAverager averager;
  if (options.camera.empty())
    RecordImages(options, &extractor, &normalizer, &averager);
  else
    RecordSource(options, config, &extractor, &normalizer, &averager);
  if (averager.frames() == 0)
    throw InputError(options.camera.empty()
                         ? "no usable hand in any of the " + std::to_string(options.images.size()) +
                               " image(s)"
                         : "no usable hand in any frame of " + options.camera);
  const int used = averager.frames();
  const std::string file = store.Add(averager.Make(options.name));
  std::cout << options.out << "/" << file << ": template '" << options.name << "' from " << used
            << (options.camera.empty()
                    ? " of " + std::to_string(options.images.size()) + " image(s)"
                    : " frame(s)")
            << "\n";
  return 0;
}

}  // namespace

void AddRecordTemplatesCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<RecordOptions>();
  CLI::App* command = AddCommand(
      app, "record-templates",
      "average photos or camera frames of one gesture into a template in a store", common,
      exit_code, [options](const Config& config) { return RunRecord(*options, config); });
  command->add_option("--name", options->name, "the command the gesture gives, e.g. zoom_in")
      ->required();
  command->add_option("--out", options->out, "template store directory (created if missing)")
      ->required();
  auto* images = command->add_option("--images", options->images, "photos of the gesture");
  auto* camera =
      command->add_option("--camera", options->camera,
                          "camera (/dev/videoN or N), video file or image folder to record from");
  images->excludes(camera);
  command->add_option("--frames", options->frames, "usable frames to average (with --camera)");
  command->add_option("--countdown", options->countdown_s,
                      "seconds of frames shown before recording starts (default 3)");
  command->add_flag("!--no-window", options->window,
                    "describe the mask on stderr even when a display exists");
}

}  // namespace handar
