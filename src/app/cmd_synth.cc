// `handar synth`: synthetic scenes with exact ground truth (synth/scene_generator.h):
// DIR/frames/NNNNNN.png, DIR/masks/NNNNNN.png and DIR/gt.jsonl, every file written
// through a temporary file and a rename; gt.jsonl last, so a folder with one is whole.
// A progress bar goes to stderr when it is a terminal.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "app/cli_common.h"
#include "core/atomic_file.h"
#include "synth/background_pool.h"
#include "synth/hand_pose.h"
#include "synth/scene_generator.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

struct SynthOptions {
  std::string out;
  int frames = 100;
  uint64_t seed = 1;
  std::string gesture, sequence, size;
  std::vector<std::string> backgrounds;
  bool marker = false;
  int skin_tone = -1;
  int jpeg_quality = 0;  // frames as JPEG of this quality; 0: PNG
};

void WritePng(const cv::Mat& image, const std::string& path, int jpeg_quality = 0) {
  std::vector<unsigned char> png;
  const bool ok = jpeg_quality > 0
                      ? cv::imencode(".jpg", image, png, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality})
                      : cv::imencode(".png", image, png);
  if (!ok) throw RuntimeFailure("synth: cannot encode " + path);
  WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

void ShowSynthProgress(int done, int total, double seconds) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::fprintf(stderr, "\r[%s%s] %d/%d frames  %.1f fps", std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), done, total,
               seconds > 0 ? done / seconds : 0.0);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

// The config's synth section with the command line's choices on top.
SynthParams Params(const SynthOptions& o, const Config& config) {
  SynthParams p = config.synth;
  if (!o.gesture.empty()) {
    if (o.gesture != "none" && o.gesture != "cycle")
      PoseForGesture(o.gesture);  // InputError naming the choices
    p.gesture = o.gesture;
  }
  if (!o.sequence.empty()) p.sequence = o.sequence;
  if (o.marker) p.marker = true;
  if (o.skin_tone >= 0) p.skin_tone = o.skin_tone;
  if (!o.size.empty()) {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    std::istringstream in(o.size);
    if (!(in >> w >> x >> h) || x != 'x' || in >> rest)
      throw InputError("synth: --size must be WIDTHxHEIGHT, e.g. 640x480 (got '" + o.size + "')");
    p.width = w;
    p.height = h;
  }
  p.backgrounds = ResolveBackgrounds(o.backgrounds);
  if (o.frames < 1) throw InputError("synth: --frames must be at least 1");
  if (p.marker && p.gesture.size() && p.sequence != "two-hands" && p.sequence != "in-front")
    throw InputError(
        "synth: --marker needs the left hand: use it without --gesture or with "
        "--sequence two-hands");
  ValidateParams(p, "synth");
  return p;
}

int RunSynth(const SynthOptions& options, const Config& config) {
  const SynthParams params = Params(options, config);
  if (fs::exists(options.out) && !fs::is_directory(options.out))
    throw InputError("synth: --out " + options.out + " exists and is not a folder");
  SceneGenerator generator(params, options.seed);
  for (const char* sub : {"frames", "masks"})
    CreateOutputDirectory((fs::path(options.out) / sub).string());
  const bool progress = isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  std::string lines;
  cv::Mat bgr, mask;
  FrameTruth truth;
  for (int i = 0; i < options.frames; ++i) {
    char name[32], frame_name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    std::snprintf(frame_name, sizeof frame_name, "%06d.%s", i,
                  options.jpeg_quality ? "jpg" : "png");
    generator.Render(i, &bgr, &mask, &truth);
    WritePng(bgr, options.out + "/frames/" + frame_name, options.jpeg_quality);
    WritePng(mask, options.out + "/masks/" + name);
    lines += TruthToJson(truth, std::string("frames/") + frame_name).dump() + "\n";
    if (progress)
      ShowSynthProgress(i + 1, options.frames,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  WriteFileAtomically(options.out + "/gt.jsonl", lines);
  return 0;
}

}  // namespace

void AddSynthCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<SynthOptions>();
  CLI::App* command = AddCommand(
      app, "synth", "synthetic hand scenes with exact ground truth (frames, masks, gt.jsonl)",
      common, exit_code, [options](const Config& config) { return RunSynth(*options, config); });
  command->add_option("--out", options->out, "output folder")->required();
  command->add_option("--frames", options->frames, "number of frames (default 100)");
  command->add_option("--seed", options->seed, "seed of every random choice (default 1)");
  command->add_option("--gesture", options->gesture,
                      "right hand showing zoom_in|zoom_out|rotate_x|rotate_y|rotate_z, none "
                      "(no-command shapes, labelled null) or cycle (one command after another "
                      "every 1.5 s); default: the left marker hand");
  command->add_option("--sequence", options->sequence,
                      "smooth|static|fast|flip|leave|two-hands|in-front (default smooth)");
  command->add_option(
      "--background", options->backgrounds,
      "background photo(s) or folder(s) of photos, one picked by the seed (default: "
      "assets/backgrounds)");
  command->add_flag("--marker", options->marker, "an ArUco marker fixed in the left hand's frame");
  command->add_option("--size", options->size, "frame size WIDTHxHEIGHT (default 640x480)");
  command
      ->add_option("--jpeg-quality", options->jpeg_quality,
                   "write the frames as JPEG of this quality (default: PNG)")
      ->check(CLI::Range(1, 100));
  command->add_option("--skin-tone", options->skin_tone,
                      "Fitzpatrick type 1-6 (default: drawn from the seed)");
}

}  // namespace handar
