// `handar record-templates`: a gesture template averaged from photos of a hand or from
// frames of a camera, video file or image folder (the same OpenFrameSource path), added
// to a template store; with --per-template K, one template for every K usable frames
// (views of the gesture the hand turns through). Frames whose segmentation is poor are
// skipped with the reason.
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
  int per_template = 0;  // usable frames per template; 0: all of them in one
  double countdown_s = 3;
  bool window = true;
};

// Usable frames into templates: all in one, or one for every `per_template` of them; a
// last short group is kept when it holds at least half as many.
class TemplateGroups {
 public:
  TemplateGroups(const std::string& name, int per_template)
      : name_(name), per_template_(per_template) {}
  void Add(const GestureInput& input) {
    averager_.Add(input);
    ++frames_;
    if (per_template_ > 0 && averager_.frames() == per_template_) Close();
  }
  // Closes the last group; says so when it is too short to keep.
  void Finish() {
    const int left = averager_.frames();
    if (left == 0) return;
    if (per_template_ == 0 || 2 * left >= per_template_) return Close();
    std::cerr << "handar: dropping the last " << left << " frame(s): fewer than half of "
              << per_template_ << " per template\n";
    averager_ = TemplateAverager();
  }
  int frames() const { return frames_; }  // usable frames added
  const std::vector<GestureTemplate>& made() const { return made_; }

 private:
  void Close() {
    made_.push_back(averager_.Make(name_));
    averager_ = TemplateAverager();
  }
  std::string name_;
  int per_template_;
  TemplateAverager averager_;
  int frames_ = 0;
  std::vector<GestureTemplate> made_;
};

// Photos: each checked and averaged.
void RecordImages(const RecordOptions& options, HandFeatureExtractor* extractor,
                  HandNormalizer* normalizer, TemplateGroups* groups) {
  std::vector<Hand> hands;
  GestureInput input;
  for (const std::string& path : options.images) {
    const cv::Mat image = LoadBgrImage(path);
    extractor->Process(image, &hands);
    if (const auto why = MakeGestureInput(hands, image, normalizer, &input)) {
      std::cerr << "handar: skipping " << path << ": " << *why << "\n";
      continue;
    }
    groups->Add(input);
  }
}

// A frame source: a countdown (by frame time), then frames until `frames` usable ones,
// each shown with its mask; a poor one is said once when the reason changes.
void RecordSource(const RecordOptions& options, const Config& config,
                  HandFeatureExtractor* extractor, HandNormalizer* normalizer,
                  TemplateGroups* groups) {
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
  while (groups->frames() < options.frames && preview.IsOpen() && source->Read(frame)) {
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
      groups->Add(input);
      last_reason.clear();
    }
    preview.Show(frame.image, extractor->mask(),
                 std::to_string(groups->frames()) + "/" + std::to_string(options.frames) +
                     " frames" + (why ? " (skipped: " + *why + ")" : ""),
                 frame.t);
  }
  if (groups->frames() < options.frames) {
    const std::string end = source->EndReason();
    std::cerr << "handar: " << source->Name()
              << (preview.IsOpen() ? " ended" + (end.empty() ? "" : " (" + end + ")")
                                   : std::string(" window closed"))
              << " after " << groups->frames() << " of " << options.frames << " usable frames\n";
  }
  if (skipped) std::cerr << "handar: " << skipped << " frame(s) skipped\n";
}

int RunRecord(const RecordOptions& options, const Config& config) {
  if (options.images.empty() == options.camera.empty())
    throw InputError("record-templates: give either --images or --camera");
  if (!options.camera.empty() && options.frames < 1)
    throw InputError("record-templates: --camera needs --frames N (N >= 1)");
  if (options.per_template < 0)
    throw InputError("record-templates: --per-template must be 1 or more (0: one template)");
  TemplateStore store = TemplateStore::LoadOrEmpty(options.out, config.hand_template);
  HandFeatureExtractor extractor(config.features);
  HandNormalizer normalizer(store.params());
  TemplateGroups groups(options.name, options.per_template);
  if (options.camera.empty())
    RecordImages(options, &extractor, &normalizer, &groups);
  else
    RecordSource(options, config, &extractor, &normalizer, &groups);
  groups.Finish();
  if (groups.frames() == 0)
    throw InputError(options.camera.empty()
                         ? "no usable hand in any of the " + std::to_string(options.images.size()) +
                               " image(s)"
                         : "no usable hand in any frame of " + options.camera);
  if (groups.made().empty())
    throw InputError("only " + std::to_string(groups.frames()) +
                     " usable frame(s), fewer than half of --per-template " +
                     std::to_string(options.per_template));
  // One template of all the photos says how many there were.
  const std::string of_all = options.camera.empty() && options.per_template == 0
                                 ? " of " + std::to_string(options.images.size())
                                 : "";
  const char* unit = options.camera.empty() ? " image(s)" : " frame(s)";
  // Each template's PNG, then the index naming it: a failure keeps the store whole.
  for (const GestureTemplate& made : groups.made()) {
    const std::string file = store.Add(made);  // before the line: no half line on failure
    std::cout << options.out << "/" << file << ": template '" << options.name << "' from "
              << made.frames << of_all << unit << "\n";
  }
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
  command->add_option("--per-template", options->per_template,
                      "one template for every K usable frames or photos, e.g. while the hand "
                      "turns (default 0: one template of all)");
  command->add_option("--countdown", options->countdown_s,
                      "seconds of frames shown before recording starts (default 3)");
  command->add_flag("!--no-window", options->window,
                    "describe the mask on stderr even when a display exists");
}

}  // namespace handar
