// `handar calibrate-camera` (Zhang calibration on chessboard views, 004 section 3.3) and
// `handar calibrate-hand` (the user's fingertip layout from views of the hand lying on
// the board's plane). Views that cannot be used are named on stderr with the reason.
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/cli_common.h"
#include "app/frame_inputs.h"
#include "app/json_out.h"
#include "app/pose_pipeline.h"
#include "core/atomic_file.h"
#include "io/image_io.h"
#include "io/open_frame_source.h"
#include "vision/hand_calibration.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

struct BoardOptions {
  std::string board = "9x6";
  double square_mm = 25;
  std::string out;
  BoardSpec spec() const { return {ParseBoardSize(board), square_mm}; }
};

void AddBoardOptions(CLI::App* command, BoardOptions* options) {
  command->add_option("--board", options->board, "inner corners COLSxROWS")
      ->required()
      ->capture_default_str();
  command->add_option("--square-mm", options->square_mm, "side of one square, mm")
      ->required()
      ->check(CLI::PositiveNumber);
  command->add_option("--out", options->out, "output file")->required();
}

// Chessboard photos are often grey; any 8-bit image will do.
cv::Mat LoadGrayImage(const std::string& path) {
  if (!fs::exists(path)) throw InputError("no such file");
  if (fs::is_directory(path)) throw InputError("is a directory");
  cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw InputError("not a readable image");
  return image;
}

void Skip(const std::string& what, const std::string& why) {
  std::cerr << "handar: skipping " << what << ": " << why << "\n";
}

struct CalibrateCameraOptions {
  BoardOptions board;
  std::vector<std::string> images;
  std::string video, camera;
  int views = 15;
};

// Views from a stream, taken when the board has held still somewhere new.
void CollectSteadyViews(FrameSource* source, ChessboardDetector* detector,
                        SteadyBoardCollector* collector, int wanted,
                        std::vector<std::vector<cv::Point2f>>* views,
                        std::vector<std::string>* names, cv::Size* size) {
  Frame frame;
  while (static_cast<int>(views->size()) < wanted && source->Read(frame)) {
    if (!size->empty() && frame.image.size() != *size)
      throw InputError(source->Name() + ": frame size changed within the stream");
    *size = frame.image.size();
    const BoardView view = detector->Detect(frame.image);
    if (collector->Offer(view.corners)) {
      views->push_back(view.corners);
      names->push_back(source->Name() + " frame " + std::to_string(frame.index));
      std::cerr << "\rcalibrate-camera: " << views->size() << "/" << wanted << " views"
                << std::flush;
    }
  }
  if (!views->empty()) std::cerr << "\n";
  if (static_cast<int>(views->size()) < wanted && !source->EndReason().empty())
    std::cerr << "handar: " << source->Name() << ": " << source->EndReason() << "\n";
}

int RunCalibrateCamera(const CalibrateCameraOptions& options, const Config& config) {
  const int sources = !options.images.empty() + !options.video.empty() + !options.camera.empty();
  if (sources != 1) throw InputError("give exactly one of --images, --video and --camera");
  const BoardSpec board = options.board.spec();
  ChessboardDetector detector(config.calibration, board);
  std::vector<std::vector<cv::Point2f>> views;
  std::vector<std::string> names;
  cv::Size size;
  if (!options.video.empty() || !options.camera.empty()) {
    // A camera is read like a recording: views are taken as the board holds still.
    SteadyBoardCollector collector(config.calibration);
    SourceOptions source_options;
    source_options.camera = ToCameraOptions(config.camera);
    const auto source = options.video.empty() ? OpenFrameSource(options.camera, source_options)
                                              : OpenVideoFile(options.video);
    CollectSteadyViews(source.get(), &detector, &collector, options.views, &views, &names, &size);
  }
  for (const std::string& path : ExpandImages(options.images)) {
    cv::Mat image;
    try {
      image = LoadGrayImage(path);
    } catch (const Error& e) {
      Skip(path, e.what());
      continue;
    }
    if (!size.empty() && image.size() != size) {
      Skip(path, "size " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                     " differs from the first view's");
      continue;
    }
    const BoardView view = detector.Detect(image);
    if (!view.rejected.empty()) {
      Skip(path, view.rejected);
      continue;
    }
    size = image.size();
    views.push_back(view.corners);
    names.push_back(path);
  }
  const CalibrationResult result = CalibrateCamera(config.calibration, board, views, size);
  CalibrationReport report{result.per_view_errors, board.inner_corners.width,
                           board.inner_corners.height, board.square_mm};
  WriteFileAtomically(options.board.out, CameraModelYaml(result.camera, &report));
  for (size_t i = 0; i < names.size(); ++i)
    std::cout << "  " << names[i] << ": " << RoundTo(result.per_view_errors[i], 0.001) << " px\n";
  const CameraModel& c = result.camera;
  std::cout << options.board.out << ": " << views.size() << " views, RMS "
            << RoundTo(c.avg_reprojection_error, 0.001) << " px, fx " << RoundTo(c.fx(), 0.01)
            << " fy " << RoundTo(c.fy(), 0.01) << " cx " << RoundTo(c.cx(), 0.01) << " cy "
            << RoundTo(c.cy(), 0.01) << "\n";
  return 0;
}

struct HandOptions {
  BoardOptions board;
  std::vector<std::string> images;
  std::string intrinsics;
};

int RunCalibrateHand(const HandOptions& options, const Config& config) {
  const CameraModel camera = ReadCameraModel(options.intrinsics);
  const BoardSpec board = options.board.spec();
  ChessboardDetector detector(config.calibration, board);
  HandFeatureExtractor extractor(config.features);
  const HandSide marker = MarkerSide(config);
  std::vector<HandCalibrationView> views;
  std::vector<Hand> hands;
  for (const std::string& path : ExpandImages(options.images)) {
    const cv::Mat image = LoadBgrImage(path);
    CheckFrameSize(camera, image.size(), path);
    const BoardView board_view = detector.Detect(image);
    if (!board_view.rejected.empty()) {
      Skip(path, board_view.rejected);
      continue;
    }
    extractor.Process(image, &hands);
    const Hand* hand = FindMarkerHand(hands, marker);
    const PoseObservation obs =
        hand ? ObservationFromHand(*hand, marker, config.features.identity.palm_faces_camera)
             : PoseObservation{};
    int named = 0;
    for (int i = 0; i < 5; ++i) named += obs.present[i] && obs.order_known;
    if (named < 5 || !obs.present[kPalmPoint]) {
      Skip(path, hand ? "the hand does not show five named fingertips" : "no hand found");
      continue;
    }
    HandCalibrationView view;
    view.board_corners = board_view.corners;
    for (int i = 0; i < 5; ++i) view.fingertips[i] = obs.points[i];
    view.palm_center = obs.points[kPalmPoint];
    views.push_back(view);
  }
  const HandCalibrationResult result = CalibrateHand(camera, board, views);
  WriteFileAtomically(options.board.out, HandModelToJson(result.model).dump(2) + "\n");
  std::cout << options.board.out << ": hand model from " << views.size()
            << " views, reprojection RMS " << RoundTo(result.reproj_px, 0.01) << " px\n";
  return 0;
}

}  // namespace

void AddCalibrateCameraCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<CalibrateCameraOptions>();
  CLI::App* command = AddCommand(
      app, "calibrate-camera", "camera intrinsics from chessboard views (OpenCV YAML)", common,
      exit_code, [options](const Config& config) { return RunCalibrateCamera(*options, config); });
  command->add_option("--images", options->images, "chessboard photos (or folders of them)");
  command->add_option("--video", options->video,
                      "a video of the board: views are taken where it holds still");
  command->add_option("--camera", options->camera,
                      "camera (/dev/videoN or N; a video file or image folder reads the same way)");
  command->add_option("--views", options->views, "views to collect from --video")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  AddBoardOptions(command, &options->board);
}

void AddCalibrateHandCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<HandOptions>();
  CLI::App* command = AddCommand(
      app, "calibrate-hand",
      "hand model from views of the outstretched hand lying beside the board, board in view",
      common, exit_code,
      [options](const Config& config) { return RunCalibrateHand(*options, config); });
  command->add_option("--images", options->images, "photos (or folders of them)")->required();
  command->add_option("--intrinsics", options->intrinsics, "camera file (calibrate-camera)")
      ->required();
  AddBoardOptions(command, &options->board);
}

}  // namespace handar
