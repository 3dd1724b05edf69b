// `handar locate-surface --rig RIG.yml --image VISIBLE.png --out SURFACE.yml [target]`:
// the surface's pose from one visible frame of its printed ArUco target (Kurz 4.3; one
// frame captured when the GUI is placed, the spray-on reference of section 6), carried
// into the thermal camera with the rig's extrinsics and written as a surface file
// (thermal/surface_mapper.h) for `handar touch --surface`.
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "app/cli_common.h"
#include "app/json_out.h"
#include "app/surface_file.h"
#include "core/atomic_file.h"
#include "thermal/surface_target.h"
#include "thermal/thermal_calibration.h"

namespace handar {
namespace {

struct LocateSurfaceOptions {
  std::string rig, image, out, mesh;
  SurfaceTargetSpec target;
  std::string markers = "4x1";
  std::vector<double> origin_mm = {0, 0};
  std::vector<double> plane_mm = {-1000, -1000, 2000, 2000};
};

int RunLocateSurface(LocateSurfaceOptions options) {
  static const std::regex kGrid("([0-9]{1,2})[xX]([0-9]{1,2})");
  std::smatch m;
  if (!std::regex_match(options.markers, m, kGrid))
    throw InputError("--markers '" + options.markers + "': expected COLSxROWS, e.g. 4x1");
  options.target.markers_x = std::stoi(m[1]);
  options.target.markers_y = std::stoi(m[2]);
  options.target.origin_mm = {options.origin_mm[0], options.origin_mm[1]};
  if (!(options.plane_mm[2] > 0 && options.plane_mm[3] > 0))
    throw InputError("--plane-mm: width and height must be positive");
  const ThermalRig rig = ReadThermalRig(options.rig);
  cv::Mat frame;
  try {
    frame = cv::imread(options.image, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
  }
  if (frame.empty()) throw InputError(options.image + ": not a readable image");
  CheckFrameSize(rig.visible, frame.size(), options.image);
  SurfaceTracker tracker(options.target, rig.visible);
  const auto observation = tracker.Track(frame);
  if (!observation)
    throw InputError(options.image + ": no marker of the surface target found (" +
                     options.target.dictionary + ", ids from " +
                     std::to_string(options.target.first_id) + ")");
  SurfaceMapping mapping;
  mapping.thermal = rig.thermal;
  mapping.surface_to_thermal = rig.visible_to_thermal.Compose(observation->surface_to_camera);
  mapping.plane_mm = cv::Rect2d(options.plane_mm[0], options.plane_mm[1], options.plane_mm[2],
                                options.plane_mm[3]);
  mapping.markers = observation->markers;
  mapping.reproj_px = observation->reproj_px;
  mapping.surface_to_visible = observation->surface_to_camera;
  if (!options.mesh.empty()) {
    LoadSurfaceMesh(options.mesh);  // a bad mesh stops here, before the file is written
    // Stored relative to the surface file's folder, where ReadSurfaceMapping looks for it.
    namespace fs = std::filesystem;
    mapping.mesh_file =
        fs::proximate(fs::absolute(options.mesh), fs::absolute(options.out).parent_path()).string();
  }
  WriteFileAtomically(options.out, SurfaceMappingYaml(mapping));
  const cv::Vec3d& t = mapping.surface_to_thermal.translation;
  std::cout << options.out << ": " << mapping.markers << " marker(s), RMS "
            << RoundTo(mapping.reproj_px, 0.001) << " px; surface origin at (" << RoundTo(t[0])
            << ", " << RoundTo(t[1]) << ", " << RoundTo(t[2]) << ") mm from the thermal camera\n";
  return 0;
}

}  // namespace

void AddLocateSurfaceCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<LocateSurfaceOptions>();
  CLI::App* command = AddCommand(
      app, "locate-surface",
      "surface pose from its ArUco target in one visible frame, for touch --surface", common,
      exit_code, [options](const Config&) { return RunLocateSurface(*options); });
  command->add_option("--rig", options->rig, "camera-pair YAML from calibrate-thermal")->required();
  command->add_option("--image", options->image, "visible frame showing the target")->required();
  command->add_option("--out", options->out, "surface YAML file")->required();
  command->add_option("--dictionary", options->target.dictionary, "ArUco dictionary")
      ->capture_default_str();
  command->add_option("--markers", options->markers, "markers COLSxROWS")->capture_default_str();
  command->add_option("--marker-mm", options->target.marker_mm, "marker side, mm")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--separation-mm", options->target.separation_mm, "gap between markers, mm")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--first-id", options->target.first_id, "id of the first marker")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command
      ->add_option("--origin-mm", options->origin_mm,
                   "X,Y: the first marker's top-left corner in surface mm")
      ->delimiter(',')
      ->expected(2);
  command->add_option("--mesh", options->mesh,
                      "surface triangle mesh (OBJ, glTF) in surface mm, instead of the plane");
  command
      ->add_option("--plane-mm", options->plane_mm,
                   "X,Y,W,H: the surface plane's extent in surface mm (default 2 m square)")
      ->delimiter(',')
      ->expected(4);
}

}  // namespace handar
