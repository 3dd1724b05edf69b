// `handar touch --thermal DIR [--mm-per-px F] [--json]`: touch events of a recorded
// thermal sequence, one per physical touch, as the touch line of DESIGN.md.
#include <iostream>

#include "app/cli_common.h"
#include "app/json_out.h"
#include "io/thermal_sequence.h"
#include "thermal/kurz_detector.h"
#include "thermal/touch_detector.h"

namespace handar {
namespace {

struct TouchOptions {
  std::string thermal;
  double mm_per_px = 0;
  bool json = false;
  std::string detector = "touch";
};

void PrintEvent(const TouchEvent& e, bool json) {
  if (json) {
    const nlohmann::ordered_json line = {
        {"event", "touch"},     {"frame", e.frame},     {"t", RoundTo(e.t, 0.0001)},
        {"x", RoundTo(e.px.x)}, {"y", RoundTo(e.px.y)}, {"radius_px", RoundTo(e.radius_px)}};
    std::cout << line.dump() << "\n";
  } else {
    std::cout << "frame " << e.frame << " t=" << RoundTo(e.t, 0.001) << " s: touch at ("
              << RoundTo(e.px.x, 0.1) << ", " << RoundTo(e.px.y, 0.1) << ") px, radius "
              << RoundTo(e.radius_px, 0.1) << " px, contrast " << RoundTo(e.contrast_c, 0.01)
              << " K\n";
  }
}

int RunTouch(const TouchOptions& options, const Config& config) {
  ThermalSequenceSource source(options.thermal);
  double mm_per_px = options.mm_per_px;
  if (mm_per_px <= 0) {
    if (!source.meta().mm_per_px)
      throw InputError(options.thermal +
                       ": no surface scale: give --mm-per-px or \"mm_per_px\" in meta.json");
    mm_per_px = *source.meta().mm_per_px;
  }
  TouchDetector detector(config.touch, mm_per_px);
  KurzDetector kurz(config.kurz, mm_per_px);
  BlobEventGrouper grouper;
  const bool baseline = options.detector == "kurz";
  Frame frame;
  std::vector<TouchEvent> events;
  std::vector<ThermalBlob> blobs;
  int frames = 0;
  while (source.Read(frame)) {
    ++frames;
    if (baseline) {
      kurz.Detect(frame.image, &blobs);
      grouper.Process(blobs, frame.t, frame.index, mm_per_px, &events);
    } else {
      detector.Process(frame.image, frame.t, frame.index, &events);
    }
    for (const TouchEvent& e : events) PrintEvent(e, options.json);
  }
  std::cout.flush();
  const ThermalSkips& skips = source.skips();
  if (skips.Total() > 0)
    std::cerr << "handar: " << options.thermal << ": skipped " << skips.Total() << " of "
              << source.FrameCount() << " frame(s): " << skips.Describe() << "\n";
  if (skips.repaired_pixels > 0)
    std::cerr << "handar: " << options.thermal << ": replaced " << skips.repaired_pixels
              << " no-data pixel(s) (0 or 65535) by their previous value\n";
  if (frames == 0) throw InputError(options.thermal + ": no usable frame");
  return 0;
}

}  // namespace

void AddTouchCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<TouchOptions>();
  CLI::App* command = AddCommand(
      app, "touch", "touch events from a recorded thermal sequence (16-bit PNG folder)", common,
      exit_code, [options](const Config& config) { return RunTouch(*options, config); });
  command->add_option("--thermal", options->thermal, "thermal sequence folder")->required();
  command
      ->add_option("--mm-per-px", options->mm_per_px,
                   "surface millimetres per thermal pixel (default: meta.json's mm_per_px)")
      ->check(CLI::PositiveNumber);
  command->add_flag("--json", options->json, "one JSON line per touch");
  command
      ->add_option("--detector", options->detector,
                   "touch (residual-heat memory, default) or kurz (the paper's 4.2 baseline)")
      ->check(CLI::IsMember({"touch", "kurz"}));
}

}  // namespace handar
