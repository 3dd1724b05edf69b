// Surface mapping against known answers: ray/triangle hits computed by hand, the thermal
// pixel of a surface point mapped back to that point through a distorted camera, the
// ArUco target's pose tracked in a rendered frame, the calibration file read back, the
// board corners put in one order whichever end the detector starts from, the rig
// calibrated from simulated heated-pattern views, and a small numpad experiment.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "bench/numpad_eval.h"
#include "core/errors.h"
#include "synth/thermal_rig.h"
#include "thermal/surface_mapper.h"
#include "thermal/surface_target.h"
#include "thermal/thermal_calibration.h"

namespace handar {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "handar_surface_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(SurfaceMapping, RayHitsThePlaneWhereComputedByHand) {
  const SurfaceMesh plane = PlaneMesh({0, 0, 100, 50});
  auto hit = IntersectRay(plane, {10, 20, -100}, {0, 0, 2});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(cv::norm(hit->point_mm - cv::Vec3d(10, 20, 0)), 0, 1e-12);
  EXPECT_NEAR(hit->distance_mm, 100, 1e-12);
  // Slanted: from (0, 0, -100) towards (1, 0.5, 1) reaches (100, 50, 0) at the corner.
  hit = IntersectRay(plane, {0, 0, -100}, {0.99, 0.495, 1});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point_mm[0], 99, 1e-9);
  EXPECT_NEAR(hit->point_mm[1], 49.5, 1e-9);
  EXPECT_FALSE(IntersectRay(plane, {150, 20, -100}, {0, 0, 1}));  // beside the rectangle
  EXPECT_FALSE(IntersectRay(plane, {10, 20, -100}, {0, 0, -1}));  // looking away
  EXPECT_FALSE(IntersectRay(plane, {10, 20, -100}, {1, 0, 0}));   // parallel
  // Two stacked planes: the nearer one is hit.
  SurfaceMesh two = plane;
  for (const cv::Vec3d& v : PlaneMesh({0, 0, 100, 50}).vertices)
    two.vertices.push_back(v + cv::Vec3d(0, 0, -30));
  two.triangles.push_back({4, 5, 6});
  two.triangles.push_back({4, 6, 7});
  hit = IntersectRay(two, {10, 20, -100}, {0, 0, 1});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point_mm[2], -30, 1e-12);
  EXPECT_GE(hit->triangle, 2);
}

TEST(SurfaceMapping, FrontoParallelCameraMapsPixelsByFocalLengthAndDistance) {
  CameraModel camera;
  camera.image_size = {160, 120};
  camera.camera_matrix = cv::Matx33d(150, 0, 80, 0, 150, 60, 0, 0, 1);
  SurfaceMapper mapper(camera, PlaneMesh({-500, -500, 1000, 1000}));
  // Camera 300 mm in front of the surface point (20, 10): pixel (80, 60) sees it, and one
  // pixel is 300 / 150 = 2 mm.
  mapper.SetSurfacePose(LookAtSurface({20, 10}, 300, 0, 0, 0));
  auto hit = mapper.MapPixel({80, 60});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point_mm[0], 20, 1e-9);
  EXPECT_NEAR(hit->point_mm[1], 10, 1e-9);
  hit = mapper.MapPixel({95, 40});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point_mm[0], 50, 1e-9);
  EXPECT_NEAR(hit->point_mm[1], -30, 1e-9);
  EXPECT_NEAR(*MmPerPixelAt(mapper, {80, 60}), 2.0, 1e-9);
  const auto local = mapper.LocalImageToSurface({80, 60});
  ASSERT_TRUE(local);
  EXPECT_NEAR((*local)(0, 2), 20 - 2 * 80, 1e-9);
}

TEST(SurfaceMapping, TiltedDistortedCameraMapsItsOwnProjectionBack) {
  const ThermalRig rig = SimulatedThermalRig();
  SurfaceMapper mapper(rig.thermal, PlaneMesh({-200, -200, 400, 400}));
  const RigidPose pose = LookAtSurface({37.5, 50}, 350, 30, 120, 10);
  mapper.SetSurfacePose(pose);
  for (const cv::Vec3d point : {cv::Vec3d(0, 0, 0), cv::Vec3d(75, 100, 0), cv::Vec3d(60, 10, 0)}) {
    const cv::Point2d px = mapper.ProjectToThermal(point);
    const auto hit = mapper.MapPixel(px);
    ASSERT_TRUE(hit);
    EXPECT_LT(cv::norm(hit->point_mm - point), 1e-3) << point;
  }
  // LookAtSurface: the look-at point is on the optical axis at the given distance.
  const cv::Vec3d in_camera = pose.Apply({37.5, 50, 0});
  EXPECT_NEAR(in_camera[0], 0, 1e-9);
  EXPECT_NEAR(in_camera[1], 0, 1e-9);
  EXPECT_NEAR(in_camera[2], 350, 1e-9);
}

TEST(SurfaceMapping, SurfaceFileReadsBackAndBadFilesAreNamed) {
  SurfaceMapping mapping;
  mapping.thermal = SimulatedThermalRig().thermal;
  mapping.surface_to_thermal = LookAtSurface({10, 20}, 300, 20, 45, 5);
  mapping.plane_mm = {-50, -60, 200, 180};
  mapping.markers = 3;
  const std::string path = TempFile("surface.yml", SurfaceMappingYaml(mapping));
  const SurfaceMapping back = ReadSurfaceMapping(path);
  EXPECT_LT(cv::norm(back.surface_to_thermal.rotation - mapping.surface_to_thermal.rotation), 1e-9);
  EXPECT_LT(cv::norm(back.surface_to_thermal.translation - mapping.surface_to_thermal.translation),
            1e-9);
  EXPECT_EQ(back.plane_mm, mapping.plane_mm);
  EXPECT_EQ(back.thermal.image_size, cv::Size(160, 120));
  EXPECT_EQ(back.markers, 3);
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"nothermal.yml", "%YAML:1.0\nsurface_rvec: [0, 0, 0]\n"},
           {"garbage.yml", "not yaml at all: [\n"},
       }) {
    const std::string bad = TempFile(name, text);
    try {
      ReadSurfaceMapping(bad);
      ADD_FAILURE() << name;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadSurfaceMapping("/nonexistent/surface.yml"), Error);
}

TEST(SurfaceMapping, RigFileReadsBack) {
  ThermalRig rig = SimulatedThermalRig();
  rig.stereo_rms_px = 0.25;
  rig.views = 7;
  const ThermalRig back = ReadThermalRig(TempFile("rig.yml", ThermalRigYaml(rig)));
  EXPECT_LT(cv::norm(back.visible_to_thermal.rotation - rig.visible_to_thermal.rotation), 1e-9);
  EXPECT_LT(cv::norm(back.visible_to_thermal.translation - rig.visible_to_thermal.translation),
            1e-9);
  EXPECT_LT(cv::norm(back.thermal.camera_matrix - rig.thermal.camera_matrix), 1e-9);
  EXPECT_EQ(back.visible.image_size, cv::Size(640, 480));
  EXPECT_DOUBLE_EQ(back.stereo_rms_px, 0.25);
  EXPECT_EQ(back.views, 7);
  const std::string bad = TempFile("badrig.yml", "%YAML:1.0\nvisible: {a: 1}\n");
  EXPECT_THROW(ReadThermalRig(bad), Error);
}

// Found by fuzzing: OpenCV's YAML reader did not return on this camera file with NUL bytes
// (libFuzzer's timeout, tests/fuzz/camera_yaml/nul_bytes_timeout.yml; it hangs only in some
// runs, as if the reader went on past the NUL into whatever memory follows), and a matrix
// header asking for 100000x100000 values made OpenCV allocate 80 GB before reading them (as
// the camera file did before). Each is an InputError naming the file and the problem now, in
// every FileStorage file handar reads.
TEST(SurfaceMapping, FileStorageFilesWithNulBytesOrHugeMatrixHeadersAreInputErrors) {
  const char nul_text[] =
      "%YAML:1.0\n"
      "-\000\000\000\000\000\000\000\000%YAML:1.0\n"
      "---*i\265agh\362t: 480\n"
      "c\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000"
      "\000\000\000\000\000\000\000amer\000\000\000\000\000\000\000\000\000\000\000\000\000--\n"
      "iJ\236\230\227\015\213\305\3374:80\n"
      "camer 2: .2.252\n"
      "5\n";
  const std::string nul_yaml(nul_text, sizeof(nul_text) - 1);
  const auto huge = [](const char* key) {
    return std::string(key) + ": !!opencv-matrix\n   rows: 100000\n   cols: 100000\n   dt: d\n" +
           "   data: [ 0. ]\n";
  };
  SurfaceMapping mapping;
  mapping.thermal = SimulatedThermalRig().thermal;
  mapping.plane_mm = {0, 0, 100, 100};
  const std::string surface = SurfaceMappingYaml(mapping);
  const std::string rig = ThermalRigYaml(SimulatedThermalRig());
  // The written file with `key`'s matrix replaced by the huge header: from the key's line to
  // the next line that starts another top-level key.
  const auto with_huge = [&](const std::string& text, const char* key) {
    const size_t at = text.find(std::string("\n") + key + ":") + 1;
    size_t next = text.find('\n', at);
    while (next + 1 < text.size() && text[next + 1] == ' ') next = text.find('\n', next + 1);
    return text.substr(0, at) + huge(key) + text.substr(next + 1);
  };
  const auto reads_surface = [](const std::string& p) { ReadSurfaceMapping(p); };
  const auto reads_rig = [](const std::string& p) { ReadThermalRig(p); };
  const auto reads_camera = [](const std::string& p) { ReadCameraModel(p); };
  const struct {
    const char* name;
    std::string text;
    std::function<void(const std::string&)> read;
    const char* problem;
  } cases[] = {
      {"nul_surface.yml", nul_yaml, reads_surface, "NUL byte"},
      {"nul_rig.yml", nul_yaml, reads_rig, "NUL byte"},
      {"nul_camera.yml", nul_yaml, reads_camera, "NUL byte"},
      {"huge_surface_rvec.yml", with_huge(surface, "surface_rvec"), reads_surface,
       "'surface_rvec' needs integer rows and cols of at most 64"},
      {"huge_rotation.yml", with_huge(rig, "rotation"), reads_rig,
       "'rotation' needs integer rows and cols of at most 64"},
      {"huge_translation.yml", with_huge(rig, "translation"), reads_rig,
       "'translation' needs integer rows and cols of at most 64"},
  };
  for (const auto& c : cases) {
    const std::string path = TempFile(c.name, c.text);
    try {
      c.read(path);
      ADD_FAILURE() << c.name << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput) << c.name;
      const std::string message = e.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find(c.problem), std::string::npos) << message;
    }
  }
  EXPECT_THROW(ReadSurfaceMapping("/dev/null"), Error);  // not a regular file
}

TEST(SurfaceMapping, TargetPoseTrackedInARenderedFrame) {
  const ThermalRig rig = SimulatedThermalRig();
  SurfaceTargetSpec target;
  target.origin_mm = {-40, -45};
  const cv::Rect2d area(-60, -60, 195, 180);
  const cv::Mat sheet = DrawSurfaceTarget(target, area, 6.0);
  const RigidPose truth = LookAtSurface({37.5, 30}, 330, 25, 200, -8);
  SceneRandom random(5);
  const cv::Mat frame =
      VisibleFrame(RenderPlane(rig.visible, truth, sheet, area, 90, 2) * 0.85 + 20.0, 2, &random);
  SurfaceTracker tracker(target, rig.visible);
  const auto seen = tracker.Track(frame);
  ASSERT_TRUE(seen);
  EXPECT_EQ(seen->markers, 4);
  EXPECT_LT(seen->reproj_px, 0.5);
  // A single 30 mm strip leaves the tilt about its long axis the least certain (measured
  // 0.63 degrees here), which moves the numpad's far corner by under 2 mm.
  const RigidPose error = seen->surface_to_camera.Compose(truth.Inverse());
  EXPECT_LT(cv::norm(error.Rvec()) * 180 / CV_PI, 1.5);
  EXPECT_LT(cv::norm(seen->surface_to_camera.Apply({75, 100, 0}) - truth.Apply({75, 100, 0})), 3.0);
  EXPECT_LT(cv::norm(seen->surface_to_camera.Apply({0, 0, 0}) - truth.Apply({0, 0, 0})), 3.0);
  EXPECT_FALSE(tracker.Track(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128))));
}

TEST(SurfaceMapping, CornerOrderIsTheSameWhicheverEndTheDetectorStarts) {
  const ThermalRig rig = SimulatedThermalRig();
  const BoardSpec board{{8, 5}, 25.0};
  SceneRandom random(11);
  const RigidPose pose = RandomBoardPose(rig, board, &random);
  const CalibrationPair pair = RenderCalibrationPair(rig, board, pose, &random);
  std::vector<cv::Point2f> expected;
  std::vector<cv::Point3f> corners = BoardCorners(board);
  cv::projectPoints(corners, pose.Rvec(), pose.translation, rig.visible.camera_matrix,
                    rig.visible.distortion, expected);
  std::vector<cv::Point2f> reversed(expected.rbegin(), expected.rend());
  OrderFromDarkCorner(pair.visible, board, &reversed);
  EXPECT_LT(cv::norm(reversed[0] - expected[0]), 1e-3);
  std::vector<cv::Point2f> same = expected;
  OrderFromDarkCorner(pair.visible, board, &same);
  EXPECT_LT(cv::norm(same[0] - expected[0]), 1e-3);
  // The thermal detector finds the same board in the 160x120 frame, within a pixel
  // everywhere and a quarter of one on average.
  const std::vector<cv::Point2f> thermal = DetectThermalPattern(pair.thermal, board);
  ASSERT_EQ(thermal.size(), corners.size());
  std::vector<cv::Point2f> thermal_truth;
  const RigidPose to_thermal = rig.visible_to_thermal.Compose(pose);
  cv::projectPoints(corners, to_thermal.Rvec(), to_thermal.translation, rig.thermal.camera_matrix,
                    rig.thermal.distortion, thermal_truth);
  double worst = 0, sum = 0;
  for (size_t i = 0; i < corners.size(); ++i) {
    const double d = cv::norm(thermal[i] - thermal_truth[i]);
    worst = std::max(worst, d);
    sum += d;
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_LT(sum / static_cast<double>(corners.size()), 0.25);
}

// A small numpad experiment (the full one is make eval-numpad): the rig calibrated from
// six simulated pattern views, two device poses, every key touched once in each.
TEST(SurfaceMapping, SmallNumpadExperimentLandsEveryTouchOnItsKey) {
  NumpadEvalOptions options;
  options.runs = 2;
  options.calibration_views = 6;
  const NumpadEvalResult result = EvaluateNumpad(options);
  EXPECT_GE(result.views_used, 5);
  EXPECT_LT(result.thermal_rms_px, 0.5);
  EXPECT_LT(result.extrinsic_rotation_error_deg, 2.0);
  ASSERT_EQ(result.touches.size(), 20u);
  EXPECT_GE(result.HitFraction(), 0.99) << FormatNumpadResult(result);
  for (const NumpadTouch& t : result.touches) EXPECT_LT(t.mapping_error_mm, 5.0);
}

}  // namespace
}  // namespace handar
