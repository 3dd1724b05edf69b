// `handar calibrate-thermal --visible PATH... --thermal PATH... --board COLSxROWS
// --square-mm S --out RIG.yml`: both cameras' intrinsics and the visible-to-thermal
// transform from pairs of views of a pattern seen by both (Kurz 3.1), as
// thermal/thermal_calibration.h describes. The i-th visible and the i-th thermal image
// (directories stand for their images in name order) are one pair; a pair in which either
// camera misses the board is named on stderr and skipped.
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "app/cli_common.h"
#include "app/frame_inputs.h"
#include "app/json_out.h"
#include "core/atomic_file.h"
#include "thermal/thermal_calibration.h"

namespace handar {
namespace {

struct CalibrateThermalOptions {
  std::vector<std::string> visible, thermal;
  std::string board = "8x5";
  double square_mm = 25;
  std::string out;
};

cv::Mat ReadImage(const std::string& path, int flags) {
  cv::Mat image;
  try {
    image = cv::imread(path, flags);
  } catch (const cv::Exception&) {
  }
  return image;
}

int RunCalibrateThermal(const CalibrateThermalOptions& options, const Config& config) {
  const std::vector<std::string> visible = ExpandImages(options.visible);
  const std::vector<std::string> thermal = ExpandImages(options.thermal);
  if (visible.size() != thermal.size())
    throw InputError(std::to_string(visible.size()) + " visible but " +
                     std::to_string(thermal.size()) + " thermal image(s): give them in pairs");
  const BoardSpec board{ParseBoardSize(options.board), options.square_mm};
  ChessboardDetector detector(config.calibration, board);
  std::vector<std::vector<cv::Point2f>> visible_views, thermal_views;
  cv::Size visible_size, thermal_size;
  for (size_t i = 0; i < visible.size(); ++i) {
    const std::string pair = visible[i] + " + " + thermal[i];
    const cv::Mat v = ReadImage(visible[i], cv::IMREAD_GRAYSCALE);
    const cv::Mat t = ReadImage(thermal[i], cv::IMREAD_UNCHANGED);
    std::string why;
    if (v.empty())
      why = visible[i] + " is not a readable image";
    else if (t.empty() || t.channels() != 1)
      why = thermal[i] + " is not a one-channel image";
    else if (!visible_size.empty() && (v.size() != visible_size || t.size() != thermal_size))
      why = "image sizes differ from the first pair's";
    BoardView visible_view;
    std::vector<cv::Point2f> thermal_corners;
    if (why.empty()) {
      visible_view = detector.Detect(v);
      OrderFromDarkCorner(v, board, &visible_view.corners);
      if (!visible_view.rejected.empty()) why = "visible: " + visible_view.rejected;
    }
    if (why.empty()) {
      thermal_corners = DetectThermalPattern(t, board);
      if (thermal_corners.empty()) why = "thermal: no " + options.board + " board found";
    }
    if (!why.empty()) {
      std::cerr << "handar: skipping " << pair << ": " << why << "\n";
      continue;
    }
    visible_size = v.size();
    thermal_size = t.size();
    visible_views.push_back(visible_view.corners);
    thermal_views.push_back(thermal_corners);
  }
  const ThermalRig rig = CalibrateThermalRig(config.calibration, board, visible_views,
                                             thermal_views, visible_size, thermal_size);
  WriteFileAtomically(options.out, ThermalRigYaml(rig));
  const cv::Vec3d& t = rig.visible_to_thermal.translation;
  std::cout << options.out << ": " << rig.views << " view pairs, RMS visible "
            << RoundTo(rig.visible.avg_reprojection_error, 0.001) << " px, thermal "
            << RoundTo(rig.thermal.avg_reprojection_error, 0.001) << " px, stereo "
            << RoundTo(rig.stereo_rms_px, 0.001) << " px; thermal camera at (" << RoundTo(t[0])
            << ", " << RoundTo(t[1]) << ", " << RoundTo(t[2]) << ") mm, turned "
            << RoundTo(cv::norm(rig.visible_to_thermal.Rvec()) * 180 / CV_PI) << " deg\n";
  return 0;
}

}  // namespace

void AddCalibrateThermalCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<CalibrateThermalOptions>();
  CLI::App* command = AddCommand(
      app, "calibrate-thermal",
      "calibrate a visible + thermal camera pair from views of a pattern seen by both", common,
      exit_code, [options](const Config& config) { return RunCalibrateThermal(*options, config); });
  command->add_option("--visible", options->visible, "visible images or folders, in pair order")
      ->required();
  command
      ->add_option("--thermal", options->thermal,
                   "thermal images (16-bit centikelvin or 8-bit grey, warm bright) or folders")
      ->required();
  command->add_option("--board", options->board, "inner corners COLSxROWS")->capture_default_str();
  command->add_option("--square-mm", options->square_mm, "side of one square, mm")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--out", options->out, "camera-pair YAML file")->required();
}

}  // namespace handar
