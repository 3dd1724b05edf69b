// Camera calibration on OpenCV's own chessboard photos (tests/data/chessboard, 9x6 inner
// corners) against the intrinsics OpenCV ships beside them, the blur and no-board
// rejections, the camera file's round trip and errors, and steady-view collection on an
// image sequence.
#include "vision/camera_calibration.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "vision/camera_model.h"

namespace handar {
namespace {

namespace fs = std::filesystem;
const std::string kBoards = std::string(HANDAR_TEST_DATA) + "/chessboard";

std::vector<std::string> BoardPhotos() {
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(kBoards))
    if (entry.path().extension() == ".jpg") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

const BoardSpec kBoard{{9, 6}, 25.0};

TEST(CameraCalibration, OpenCvSamplePhotosMatchTheirShippedIntrinsics) {
  ChessboardDetector detector(ChessboardParams{}, kBoard);
  std::vector<std::vector<cv::Point2f>> views;
  cv::Size size;
  for (const auto& path : BoardPhotos()) {
    const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(image.empty()) << path;
    size = image.size();
    const BoardView view = detector.Detect(image);
    EXPECT_TRUE(view.rejected.empty()) << path << ": " << view.rejected;
    EXPECT_LT(view.edge_width_px, ChessboardParams{}.max_edge_width_px) << path;
    if (view.rejected.empty()) views.push_back(view.corners);
  }
  ASSERT_EQ(views.size(), 13u);
  const CalibrationResult result = CalibrateCamera(ChessboardParams{}, kBoard, views, size);
  const CameraModel reference = ReadCameraModel(kBoards + "/left_intrinsics.yml");
  EXPECT_LE(result.camera.avg_reprojection_error, 0.5);
  EXPECT_NEAR(result.camera.fx(), reference.fx(), 0.02 * reference.fx());
  EXPECT_NEAR(result.camera.fy(), reference.fy(), 0.02 * reference.fy());
  EXPECT_NEAR(result.camera.cx(), reference.cx(), 10);
  EXPECT_NEAR(result.camera.cy(), reference.cy(), 10);
  EXPECT_EQ(result.per_view_errors.size(), 13u);
  EXPECT_EQ(result.camera.image_size, cv::Size(640, 480));
}

TEST(CameraCalibration, BlurredAndBoardlessViewsAreRejectedWithTheReason) {
  ChessboardDetector detector(ChessboardParams{}, kBoard);
  const cv::Mat sharp = cv::imread(kBoards + "/left01.jpg", cv::IMREAD_GRAYSCALE);
  cv::Mat blurred;
  cv::GaussianBlur(sharp, blurred, cv::Size(0, 0), 3.0);
  const BoardView blur = detector.Detect(blurred);
  EXPECT_TRUE(blur.corners.empty());
  EXPECT_NE(blur.rejected.find("blur"), std::string::npos) << blur.rejected;
  const BoardView none = detector.Detect(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  EXPECT_TRUE(none.corners.empty());
  EXPECT_NE(none.rejected.find("no 9x6 board"), std::string::npos) << none.rejected;
}

TEST(CameraCalibration, TooFewViewsIsAnInputError) {
  EXPECT_THROW(CalibrateCamera(ChessboardParams{}, kBoard, {}, {640, 480}), Error);
}

TEST(CameraCalibration, BoardSizeParsing) {
  EXPECT_EQ(ParseBoardSize("9x6"), cv::Size(9, 6));
  EXPECT_EQ(ParseBoardSize("7X5"), cv::Size(7, 5));
  EXPECT_THROW(ParseBoardSize("9-6"), Error);
  EXPECT_THROW(ParseBoardSize("2x6"), Error);
}

class CameraFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("handar_camera_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string ErrorOf(const std::string& path) {
    try {
      ReadCameraModel(path);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(CameraFile, RoundTripsThroughYaml) {
  CameraModel model;
  model.camera_matrix = cv::Matx33d(612.5, 0, 321.25, 0, 610.75, 238.5, 0, 0, 1);
  model.distortion = (cv::Mat_<double>(5, 1) << -0.25, 0.1, 0.001, -0.002, 0.05);
  model.image_size = {640, 480};
  model.avg_reprojection_error = 0.31;
  const std::string path = Write("cam.yml", CameraModelYaml(model));
  const CameraModel back = ReadCameraModel(path);
  EXPECT_EQ(back.image_size, model.image_size);
  EXPECT_DOUBLE_EQ(back.fx(), 612.5);
  EXPECT_DOUBLE_EQ(back.cy(), 238.5);
  EXPECT_DOUBLE_EQ(back.distortion.at<double>(4), 0.05);
  EXPECT_DOUBLE_EQ(back.avg_reprojection_error, 0.31);
}

TEST_F(CameraFile, BadFilesNameTheProblem) {
  EXPECT_NE(ErrorOf((dir_ / "missing.yml").string()).find("no such camera file"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("junk.yml", "this is : : not yaml {")).find("junk.yml"),
            std::string::npos);
  const std::string no_k = Write("nok.yml",
                                 "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                                 "distortion_coefficients: !!opencv-matrix\n   rows: 5\n"
                                 "   cols: 1\n   dt: d\n   data: [0, 0, 0, 0, 0]\n");
  EXPECT_NE(ErrorOf(no_k).find("no 'camera_matrix'"), std::string::npos) << ErrorOf(no_k);
  const std::string nan_k = Write("nan.yml",
                                  "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                                  "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
                                  "   dt: d\n   data: [.nan, 0, 320, 0, 500, 240, 0, 0, 1]\n"
                                  "distortion_coefficients: !!opencv-matrix\n   rows: 5\n"
                                  "   cols: 1\n   dt: d\n   data: [0, 0, 0, 0, 0]\n");
  EXPECT_NE(ErrorOf(nan_k).find("NaN"), std::string::npos) << ErrorOf(nan_k);
}

// Found by libFuzzer (timeouts): OpenCV's YAML reader loops for ever on a document start
// "---" with more on its line; each such file is refused before OpenCV reads it, and so is
// one with a NUL byte. A valid file with "---" alone on its line still reads.
TEST_F(CameraFile, YamlThatOpenCvCannotReadIsRefusedFirst) {
  const std::string model = CameraModelYaml(ReadCameraModel(kBoards + "/left_intrinsics.yml"));
  ASSERT_NE(model.find("\n---\n"), std::string::npos);
  EXPECT_NO_THROW(ReadCameraModel(Write("good.yml", model)));
  const struct {
    const char* name;
    std::string text;
    const char* problem;
  } cases[] = {
      {"dash_line.yml", "%YAML:1.0\n---o:0\n 50\n-\n", "line 2: more after the document start"},
      {"directive_line.yml", "%YAML:1.\xff\xff--o:0\n -]\n50\n-]\n",
       "line 1: an unsupported '%YAML' directive"},
      {"dashes.yml",
       "%YAML:1.0\n---------------------OOO----------  d-6\n---- d\n   datpr  datprojeerror: "
       "0.25\n",
       "line 2: more after the document start"},
      {"two_documents.yml", "%YAML:1.0\n---\na: 1\n---\nb: 2\n", "line 4: a second document start"},
      {"late_directive.yml", "%YAML:1.0\n---\na: 1\n%YAML:1.0\n", "line 4: a '%YAML' directive"},
      {"nul.yml",
       std::string("%YAML:1.0\n---\nimage_width: 6\0"
                   "40\n",
                   32),
       "NUL byte"},
  };
  // A name too long for the system is no such file, not a std::filesystem exception.
  EXPECT_NE(
      ErrorOf((dir_ / (std::string(5000, 'c') + ".yml")).string()).find("no such camera file"),
      std::string::npos);
  for (const auto& c : cases) {
    const std::string path = Write(c.name, c.text);
    const std::string error = ErrorOf(path);
    EXPECT_NE(error.find(path), std::string::npos) << c.name << ": " << error;
    EXPECT_NE(error.find(c.problem), std::string::npos) << c.name << ": " << error;
  }
}

TEST_F(CameraFile, FramesOfAnotherSizeAreRejected) {
  const CameraModel model = ReadCameraModel(kBoards + "/left_intrinsics.yml");
  EXPECT_NO_THROW(CheckFrameSize(model, {640, 480}, "f.png"));
  try {
    CheckFrameSize(model, {1280, 720}, "f.png");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("1280x720 but the camera was calibrated at 640x480"),
              std::string::npos);
  }
}

// A sequence of a board image shifted in the frame: held still, moving, held still
// elsewhere, back to the first place. Views are taken at the two new still places only.
TEST(SteadyBoardCollector, TakesOneViewPerStillNewPlace) {
  const cv::Mat board = cv::imread(kBoards + "/left01.jpg", cv::IMREAD_GRAYSCALE);
  ChessboardParams params;
  ChessboardDetector detector(params, kBoard);
  SteadyBoardCollector collector(params);
  const auto frame_at = [&](double dx, double dy) {
    cv::Mat shifted;
    const cv::Matx23d m(1, 0, dx, 0, 1, dy);
    cv::warpAffine(board, shifted, m, board.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    return shifted;
  };
  std::vector<cv::Point2d> places;
  for (int f = 0; f < 8; ++f) places.emplace_back(0.1 * (f % 2), 0);   // still (sub-pixel)
  for (int f = 0; f < 6; ++f) places.emplace_back(10.0 * f, 4.0 * f);  // moving
  for (int f = 0; f < 8; ++f) places.emplace_back(60, 24);             // still, new place
  for (int f = 0; f < 8; ++f) places.emplace_back(0, 0);               // still, old place
  std::vector<int> taken;
  for (size_t f = 0; f < places.size(); ++f) {
    const BoardView view = detector.Detect(frame_at(places[f].x, places[f].y));
    if (collector.Offer(view.corners)) taken.push_back(static_cast<int>(f));
  }
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_EQ(taken[0], params.steady_frames - 1);
  EXPECT_GE(taken[1], 14);
  EXPECT_LT(taken[1], 22);
}

}  // namespace
}  // namespace handar
