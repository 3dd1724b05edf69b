// `handar touch --thermal DIR [--mm-per-px F] [--json] [--surface SURFACE.yml [--widgets
// LAYOUT.json]]`: touch events of a recorded thermal sequence, one per physical touch, as
// the touch line of docs/architecture.md; with a located surface each touch also carries its surface
// position ("surface_mm"), and with a widget layout a touch inside a widget is followed by
// a press event. `--surface-mesh FILE` (or the surface file's `mesh`) maps touches onto a
// triangle mesh instead of the plane.
#include <iostream>
#include <optional>

#include "app/cli_common.h"
#include "app/json_out.h"
#include "app/surface_file.h"
#include "io/thermal_sequence.h"
#include "thermal/kurz_detector.h"
#include "thermal/surface_mapper.h"
#include "thermal/touch_detector.h"
#include "thermal/widget_layout.h"

namespace handar {
namespace {

struct TouchOptions {
  std::string thermal;
  double mm_per_px = 0;
  bool json = false;
  std::string detector = "touch";
  std::string surface, surface_mesh, widgets;
};

// Where a touch lands on the surface and which widget it presses, when they are known.
struct TouchPlace {
  std::optional<cv::Point2d> surface_mm;
  const Widget* widget = nullptr;
};

TouchPlace PlaceTouch(const TouchEvent& e, const SurfaceMapper* mapper,
                      const WidgetLayout* layout) {
  TouchPlace place;
  if (!mapper) return place;
  if (const auto hit = mapper->MapPixel(e.px))
    place.surface_mm = {hit->point_mm[0], hit->point_mm[1]};
  if (layout && place.surface_mm) place.widget = HitTest(*layout, *place.surface_mm);
  return place;
}

void PrintEvent(const TouchEvent& e, const TouchPlace& place, bool json) {
  if (json) {
    nlohmann::ordered_json line = {
        {"event", "touch"},     {"frame", e.frame},     {"t", RoundTo(e.t, 0.0001)},
        {"x", RoundTo(e.px.x)}, {"y", RoundTo(e.px.y)}, {"radius_px", RoundTo(e.radius_px)}};
    if (place.surface_mm)
      line["surface_mm"] = {RoundTo(place.surface_mm->x), RoundTo(place.surface_mm->y)};
    std::cout << line.dump() << "\n";
    if (place.widget) {
      nlohmann::ordered_json press = {{"event", "press"},
                                      {"widget", place.widget->id},
                                      {"t", RoundTo(e.t, 0.0001)},
                                      {"frame", e.frame}};
      if (place.widget->kind == "slider")
        press["value"] = RoundTo(SliderValue(*place.widget, *place.surface_mm), 0.001);
      std::cout << press.dump() << "\n";
    }
  } else {
    std::cout << "frame " << e.frame << " t=" << RoundTo(e.t, 0.001) << " s: touch at ("
              << RoundTo(e.px.x, 0.1) << ", " << RoundTo(e.px.y, 0.1) << ") px, radius "
              << RoundTo(e.radius_px, 0.1) << " px, contrast " << RoundTo(e.contrast_c, 0.01)
              << " K";
    if (place.surface_mm)
      std::cout << ", surface (" << RoundTo(place.surface_mm->x, 0.1) << ", "
                << RoundTo(place.surface_mm->y, 0.1) << ") mm";
    if (place.widget) std::cout << ", presses " << place.widget->id;
    std::cout << "\n";
  }
}

int RunTouch(const TouchOptions& options, const Config& config) {
  if (!options.widgets.empty() && options.surface.empty())
    throw InputError("--widgets needs --surface: a press is a touch mapped into the surface");
  std::optional<SurfaceMapper> mapper;
  std::optional<WidgetLayout> layout;
  if (!options.surface_mesh.empty() && options.surface.empty())
    throw InputError("--surface-mesh needs --surface: the mesh is placed by the surface's pose");
  if (!options.surface.empty())
    mapper = LoadSurface(options.surface, options.surface_mesh).Mapper();
  if (!options.widgets.empty()) layout = LoadWidgetLayout(options.widgets);
  ThermalSequenceSource source(options.thermal);
  double mm_per_px = options.mm_per_px;
  if (mm_per_px <= 0 && source.meta().mm_per_px) mm_per_px = *source.meta().mm_per_px;
  if (mm_per_px <= 0 && mapper) {
    // The surface's scale at the image centre stands in for a scale given by hand.
    const cv::Size size = mapper->thermal().image_size;
    if (const auto scale = MmPerPixelAt(*mapper, {(size.width - 1) / 2.0, (size.height - 1) / 2.0}))
      mm_per_px = *scale;
  }
  if (mm_per_px <= 0)
    throw InputError(
        options.thermal +
        ": no surface scale: give --mm-per-px, \"mm_per_px\" in meta.json or --surface");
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
    for (const TouchEvent& e : events)
      PrintEvent(e, PlaceTouch(e, mapper ? &*mapper : nullptr, layout ? &*layout : nullptr),
                 options.json);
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
  command->add_option("--surface", options->surface,
                      "surface YAML from locate-surface: adds surface_mm to each touch");
  command->add_option("--surface-mesh", options->surface_mesh,
                      "surface triangle mesh (OBJ, glTF; surface mm) instead of the file's");
  command->add_option("--widgets", options->widgets,
                      "widget layout JSON (e.g. assets/widgets/numpad.json): press events");
}

}  // namespace handar
