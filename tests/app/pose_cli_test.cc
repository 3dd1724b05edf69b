// The calibration and pose subcommands end to end: calibrate-camera on OpenCV's photos
// (the YAML read back by OpenCV's FileStorage), pose and detect --intrinsics on rendered
// left-hand silhouettes whose hand model is known exactly, and the bad-input contract
// (missing or wrong-size intrinsics, corrupt hand model).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "app/pose_pipeline.h"
#include "support/cli_test.h"
#include "synth/silhouette.h"
#include "vision/camera_model.h"
#include "vision/hand_model.h"

namespace handar {
namespace {

namespace fs = std::filesystem;
const std::string kBoards = std::string(HANDAR_TEST_DATA) + "/chessboard";

// A run and the JSON lines of its stdout.
struct CommandRun : test::CliRun {
  std::vector<nlohmann::json> json_lines;
};

class PoseCli : public test::CliTest {
 protected:
  CommandRun Handar(const std::string& args) const {
    CommandRun run;
    static_cast<test::CliRun&>(run) = CliTest::Handar(args);
    run.json_lines = test::JsonLines(run.out);
    return run;
  }
};

TEST_F(PoseCli, CalibrateCameraWritesOpenCvYamlAndNamesRejectedViews) {
  std::string images;
  for (const char* n :
       {"01", "02", "03", "04", "05", "06", "07", "08", "09", "11", "12", "13", "14"})
    images += " " + kBoards + "/left" + n + ".jpg";
  cv::imwrite(Path("blank.png"), cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)));
  const CommandRun run = Handar("calibrate-camera --board 9x6 --square-mm 25 --out " +
                                Path("cam.yml") + " --images" + images + " " + Path("blank.png"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("skipping " + Path("blank.png") + ": no 9x6 board found"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.out.find("left02.jpg: "), std::string::npos) << run.out;  // per-view error
  cv::FileStorage fs(Path("cam.yml"), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat k, d;
  fs["camera_matrix"] >> k;
  fs["distortion_coefficients"] >> d;
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
  EXPECT_EQ(static_cast<int>(fs["image_height"]), 480);
  EXPECT_LE(static_cast<double>(fs["avg_reprojection_error"]), 0.5);
  const CameraModel reference = ReadCameraModel(kBoards + "/left_intrinsics.yml");
  EXPECT_NEAR(k.at<double>(0, 0), reference.fx(), 0.02 * reference.fx());
  EXPECT_EQ(d.total(), 5u);
  EXPECT_FALSE(fs::exists(Path("cam.yml.tmp")));
}

TEST_F(PoseCli, CalibrateCameraWithoutUsableViewsLeavesNoFile) {
  cv::imwrite(Path("blank.png"), cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)));
  const CommandRun run = Handar("calibrate-camera --board 9x6 --square-mm 25 --out " +
                                Path("cam.yml") + " --images " + Path("blank.png"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("handar: error: only 0 usable view(s)"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(Path("cam.yml")));
}

// --camera reads any FrameSource (a device, a video file or an image folder) the same way:
// a folder where each photo is held for six frames gives one view per photo, counted on
// stderr, and the calibration of the photos themselves.
TEST_F(PoseCli, CalibrateCameraFromASourceTakesSteadyViews) {
  fs::create_directories(Path("stream"));
  int frame = 0;
  for (const char* n : {"01", "02", "03", "04", "05", "06", "07", "08", "09", "11"}) {
    const cv::Mat photo = cv::imread(kBoards + "/left" + n + ".jpg");
    ASSERT_FALSE(photo.empty());
    for (int k = 0; k < 6; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "stream/%04d.png", frame++);
      cv::imwrite(Path(name), photo);
    }
  }
  const CommandRun run = Handar("calibrate-camera --board 9x6 --square-mm 25 --views 8 --out " +
                                Path("cam.yml") + " --camera " + Path("stream"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("calibrate-camera: 8/8 views"), std::string::npos) << run.err;
  const CameraModel camera = ReadCameraModel(Path("cam.yml"));
  const CameraModel reference = ReadCameraModel(kBoards + "/left_intrinsics.yml");
  EXPECT_NEAR(camera.fx(), reference.fx(), 0.03 * reference.fx());
  EXPECT_EQ(camera.image_size, cv::Size(640, 480));
  // A device that does not exist is one clear error, and no file.
  const CommandRun none = Handar("calibrate-camera --board 9x6 --square-mm 25 --out " +
                                 Path("none.yml") + " --camera /dev/video97");
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_NE(none.err.find("handar: error: "), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(Path("none.yml")));
}

// Frames of a left hand (palm toward the camera) drawn at known image positions, and a
// hand model made from the same drawing seen at 500 mm by a 600 px camera: every frame's
// pose is known.
class SilhouetteRecording : public PoseCli {
 protected:
  static constexpr double kF = 600, kZ = 500;
  void SetUp() override {
    PoseCli::SetUp();
    fs::create_directories(Path("frames"));
    CameraModel camera;
    camera.camera_matrix = cv::Matx33d(kF, 0, 319.5, 0, kF, 239.5, 0, 0, 1);
    camera.image_size = {640, 480};
    std::ofstream(Path("cam.yml")) << CameraModelYaml(camera);
    const cv::Mat background(480, 640, CV_8UC3, cv::Scalar(60, 70, 65));
    for (int f = 0; f < 12; ++f) {
      SilhouetteSpec spec;
      spec.side = HandSide::kLeft;
      spec.palm_radius = 42;
      spec.spread_deg = {10, 4, 0, -4, -8};
      spec.palm_center = {260.0 + 10 * f, 300.0 - 3 * f};
      cv::Mat mask;
      const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
      ASSERT_EQ(truth.fingertips.size(), 5u);
      if (f == 0) WriteModel(truth);
      palms_.push_back(truth.palm_center);
      char name[32];
      std::snprintf(name, sizeof name, "frames/%03d.png", f);
      cv::imwrite(Path(name), PaintSkin(mask, background, cv::Scalar(105, 140, 196), 2.0, f));
    }
  }
  void WriteModel(const SilhouetteTruth& truth) {
    std::array<Eigen::Vector3d, 5> tips;
    const auto to_3d = [&](cv::Point2d p) {
      return Eigen::Vector3d((p.x - 319.5) * kZ / kF, (p.y - 239.5) * kZ / kF, kZ);
    };
    for (int i = 0; i < 5; ++i) tips[i] = to_3d(truth.fingertips[i]);
    // Palm toward the camera: the palm normal points at the camera, -z.
    const HandModel model =
        HandModelFromPoints(tips, to_3d(truth.palm_center), {0, 0, -1}, "silhouette");
    std::ofstream(Path("hand.json")) << HandModelToJson(model).dump();
  }
  std::vector<cv::Point2d> palms_;
};

TEST_F(SilhouetteRecording, PoseFollowsTheDrawnHand) {
  const CommandRun run = Handar("pose --json --images " + Path("frames") + " --intrinsics " +
                                Path("cam.yml") + " --hand-model " + Path("hand.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_EQ(run.json_lines.size(), 12u) << run.out;
  for (size_t f = 0; f < run.json_lines.size(); ++f) {
    const auto& line = run.json_lines[f];
    EXPECT_EQ(line["frame"], f);
    for (const char* key :
         {"t", "tracked", "state", "confidence", "rvec", "tvec", "reproj_px", "fingertips"})
      EXPECT_TRUE(line.contains(key)) << key;
    ASSERT_TRUE(line["tracked"].get<bool>()) << line;
    EXPECT_EQ(line["state"], "tracked");
    EXPECT_GT(line["confidence"].get<double>(), 0.5) << line;
    EXPECT_TRUE(line["palm_faces_camera"].get<bool>());
    EXPECT_EQ(line["fingertips"].size(), 5u);
    EXPECT_LT(line["reproj_px"].get<double>(), 3.0) << line;
    // Raw frames move 10 px per frame; the filtered pose may trail by a few mm.
    const double x = (palms_[f].x - 319.5) * kZ / kF, y = (palms_[f].y - 239.5) * kZ / kF;
    const auto& t = line["tvec"];
    EXPECT_NEAR(t[2].get<double>(), kZ, 0.04 * kZ) << line;
    EXPECT_NEAR(t[0].get<double>(), x, 12) << line;
    EXPECT_NEAR(t[1].get<double>(), y, 12) << line;
  }
}

TEST_F(SilhouetteRecording, DetectAddsThePose) {
  const CommandRun run = Handar("detect --json --intrinsics " + Path("cam.yml") + " --hand-model " +
                                Path("hand.json") + " " + Path("frames/000.png"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_EQ(run.json_lines.size(), 1u);
  const auto& pose = run.json_lines[0]["pose"];
  ASSERT_TRUE(pose["tracked"].get<bool>()) << pose;
  EXPECT_NEAR(pose["tvec"][2].get<double>(), kZ, 0.04 * kZ) << pose;
}

TEST_F(SilhouetteRecording, BadInputIsOneClearError) {
  const std::string frames = " --images " + Path("frames");
  CommandRun run = Handar("pose" + frames + " --intrinsics " + Path("missing.yml"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("handar: error: " + Path("missing.yml") + ": no such camera file"),
            std::string::npos)
      << run.err;
  CameraModel small;
  small.camera_matrix = cv::Matx33d(300, 0, 160, 0, 300, 120, 0, 0, 1);
  small.image_size = {320, 240};
  std::ofstream(Path("small.yml")) << CameraModelYaml(small);
  run = Handar("pose" + frames + " --intrinsics " + Path("small.yml"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("frame is 640x480 but the camera was calibrated at 320x240"),
            std::string::npos)
      << run.err;
  EXPECT_TRUE(run.json_lines.empty());
  std::ofstream(Path("broken.json")) << "{\"format\":\"handar-hand-model\",\"version\":1,";
  run = Handar("pose" + frames + " --intrinsics " + Path("cam.yml") + " --hand-model " +
               Path("broken.json"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(Path("broken.json") + ": hand model is not valid JSON"), std::string::npos)
      << run.err;
  run = Handar("pose --intrinsics " + Path("cam.yml"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("exactly one of --images"), std::string::npos) << run.err;
}

// Folded fingers leave fewer than four points (three tips + the palm is four, two + palm
// three): those frames are not tracked, and nothing is printed as a pose.
TEST(MarkerHand, TheHandFoundAgainNearItsLastPalmStaysTheMarkerWhateverItsSide) {
  // The marker hand, called right in this frame, and a patch of background called left.
  std::vector<Hand> hands(2);
  hands[0].palm_center = {300, 300}, hands[0].palm_radius = 60, hands[0].side = HandSide::kRight;
  hands[1].palm_center = {600, 240}, hands[1].palm_radius = 30, hands[1].side = HandSide::kLeft;
  EXPECT_EQ(FindMarkerHand(hands, HandSide::kLeft), &hands[1]);
  EXPECT_EQ(FollowMarkerHand(hands, {310, 290}, 60), &hands[0]);
  EXPECT_EQ(FollowMarkerHand(hands, {590, 250}, 60), &hands[1]);  // the nearer one
  EXPECT_EQ(FollowMarkerHand(hands, {100, 100}, 60), nullptr);    // nothing where it was
}

// A lone hand is the marker when its thumb calls it left, or when its side is unknown and
// it shows the four fingertips a pose can start from; a lone right hand, or one holding
// out fewer fingers, is the gesture hand.
TEST(MarkerHand, ALoneHandIsTheMarkerOnlyWhenItCanBeTheLeftHand) {
  std::vector<Hand> lone(1);
  lone[0].palm_center = {300, 300}, lone[0].palm_radius = 60;
  lone[0].fingertips.resize(5);
  for (const HandSide side : {HandSide::kLeft, HandSide::kUnknown}) {
    lone[0].side = side;
    EXPECT_EQ(FindMarkerHand(lone, HandSide::kLeft), &lone[0]);
  }
  lone[0].side = HandSide::kRight;
  EXPECT_EQ(FindMarkerHand(lone, HandSide::kLeft), nullptr);
  lone[0].side = HandSide::kUnknown;
  lone[0].fingertips.resize(4);
  EXPECT_EQ(FindMarkerHand(lone, HandSide::kLeft), &lone[0]);
  lone[0].fingertips.resize(3);
  EXPECT_EQ(FindMarkerHand(lone, HandSide::kLeft), nullptr);
  lone[0].side = HandSide::kLeft;
  EXPECT_EQ(FindMarkerHand(lone, HandSide::kLeft), &lone[0]);
}

TEST_F(PoseCli, FewerThanFourPointsAreNotTracked) {
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  camera.image_size = {640, 480};
  std::ofstream(Path("cam.yml")) << CameraModelYaml(camera);
  fs::create_directories(Path("frames"));
  SilhouetteSpec spec;
  spec.side = HandSide::kLeft;
  spec.extended = {false, true, true, false, false};
  cv::Mat mask;
  DrawHandSilhouette(spec, &mask);
  cv::imwrite(Path("frames/0.png"),
              PaintSkin(mask, cv::Mat(480, 640, CV_8UC3, cv::Scalar(60, 70, 65)),
                        cv::Scalar(105, 140, 196), 2.0, 1));
  const CommandRun run =
      Handar("pose --json --images " + Path("frames") + " --intrinsics " + Path("cam.yml"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_EQ(run.json_lines.size(), 1u);
  EXPECT_FALSE(run.json_lines[0]["tracked"].get<bool>());
  EXPECT_TRUE(run.json_lines[0]["rvec"].is_null());
  EXPECT_TRUE(run.json_lines[0]["tvec"].is_null());
}

}  // namespace
}  // namespace handar
