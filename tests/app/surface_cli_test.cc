// `handar calibrate-thermal`, `handar locate-surface` and `handar touch --surface --widgets`
// against known answers: a rig calibrated from simulated pattern pairs close to the
// simulated truth, a surface located from a rendered frame of its target, and a simulated
// touch reported at its true surface position with a press of the widget under it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "support/cli_test.h"
#include "synth/thermal_rig.h"
#include "thermal/surface_mapper.h"
#include "thermal/surface_target.h"
#include "thermal/widget_layout.h"

namespace handar {
namespace {
namespace fs = std::filesystem;
using test::JsonLines;
using test::Slurp;

class SurfaceCli : public test::CliTest {};

TEST_F(SurfaceCli, CalibrateThermalRecoversTheSimulatedRig) {
  const ThermalRig truth = SimulatedThermalRig();
  const BoardSpec board{{8, 5}, 25.0};
  fs::create_directories(dir_ / "visible");
  fs::create_directories(dir_ / "thermal");
  SceneRandom random(21);
  for (int i = 0; i < 8; ++i) {
    const CalibrationPair pair =
        RenderCalibrationPair(truth, board, RandomBoardPose(truth, board, &random), &random);
    const std::string name = "view" + std::to_string(i) + ".png";
    cv::imwrite(Path("visible/" + name), pair.visible);
    cv::imwrite(Path("thermal/" + name), pair.thermal);
  }
  // A pair whose thermal frame shows no board is skipped with its reason.
  cv::imwrite(Path("visible/view9.png"), cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  cv::imwrite(Path("thermal/view9.png"), cv::Mat(120, 160, CV_16UC1, cv::Scalar(30000)));
  ASSERT_EQ(Run("calibrate-thermal --visible " + Path("visible") + " --thermal " + Path("thermal") +
                " --board 8x5 --square-mm 25 --out " + Path("rig.yml")),
            0)
      << err_;
  EXPECT_NE(err_.find("skipping"), std::string::npos) << err_;
  EXPECT_NE(err_.find("view9.png"), std::string::npos) << err_;
  const ThermalRig rig = ReadThermalRig(Path("rig.yml"));
  EXPECT_GE(rig.views, 6);  // the thermal board can be missed in a view or two
  EXPECT_NEAR(rig.thermal.fx(), truth.thermal.fx(), 0.02 * truth.thermal.fx());
  EXPECT_NEAR(rig.visible.fx(), truth.visible.fx(), 0.01 * truth.visible.fx());
  // Rotation and translation of the extrinsics err together (measured 2.4 degrees here);
  // what matters is where a surface point at working distance lands in the thermal image.
  const RigidPose error = rig.visible_to_thermal.Compose(truth.visible_to_thermal.Inverse());
  EXPECT_LT(cv::norm(error.Rvec()) * 180 / CV_PI, 4.0);
  EXPECT_LT(rig.stereo_rms_px, 0.6);
  const RigidPose surface = LookAtSurface({0, 0}, 350, 20, 30, 0);
  for (const cv::Vec3d point : {cv::Vec3d(0, 0, 0), cv::Vec3d(-60, 40, 0), cv::Vec3d(50, -40, 0)}) {
    SurfaceMapper estimated(rig.thermal, PlaneMesh({-200, -200, 400, 400}));
    estimated.SetSurfacePose(rig.visible_to_thermal.Compose(surface));
    SurfaceMapper exact(truth.thermal, PlaneMesh({-200, -200, 400, 400}));
    exact.SetSurfacePose(truth.visible_to_thermal.Compose(surface));
    EXPECT_LT(cv::norm(estimated.ProjectToThermal(point) - exact.ProjectToThermal(point)), 1.5)
        << point;
  }
  // Unequal numbers of images are an input error.
  fs::remove(dir_ / "thermal" / "view9.png");
  EXPECT_EQ(Run("calibrate-thermal --visible " + Path("visible") + " --thermal " + Path("thermal") +
                " --out " + Path("rig2.yml")),
            2);
  EXPECT_EQ(err_.rfind("handar: error: ", 0), 0u) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "rig2.yml"));
}

TEST_F(SurfaceCli, LocateSurfaceWritesTheTargetsPoseInTheThermalCamera) {
  const ThermalRig truth = SimulatedThermalRig();
  WriteFileAtomically(Path("rig.yml"), ThermalRigYaml(truth));
  SurfaceTargetSpec target;
  target.origin_mm = {-40, -45};
  const cv::Rect2d area(-60, -60, 195, 180);
  const RigidPose pose = LookAtSurface({37.5, 30}, 320, 20, 60, 5);
  SceneRandom random(3);
  cv::imwrite(Path("frame.png"),
              VisibleFrame(RenderPlane(truth.visible, pose, DrawSurfaceTarget(target, area, 6.0),
                                       area, 90, 2) *
                                   0.85 +
                               20.0,
                           2, &random));
  ASSERT_EQ(Run("locate-surface --rig " + Path("rig.yml") + " --image " + Path("frame.png") +
                " --origin-mm -40,-45 --out " + Path("surface.yml")),
            0)
      << err_;
  const SurfaceMapping mapping = ReadSurfaceMapping(Path("surface.yml"));
  EXPECT_EQ(mapping.markers, 4);
  const RigidPose expected = truth.visible_to_thermal.Compose(pose);
  for (const cv::Vec3d corner : {cv::Vec3d(0, 0, 0), cv::Vec3d(75, 100, 0)})
    EXPECT_LT(cv::norm(mapping.surface_to_thermal.Apply(corner) - expected.Apply(corner)), 1.0);
  // No target in view: one error line, no file.
  cv::imwrite(Path("blank.png"), cv::Mat(480, 640, CV_8UC1, cv::Scalar(200)));
  EXPECT_EQ(Run("locate-surface --rig " + Path("rig.yml") + " --image " + Path("blank.png") +
                " --out " + Path("none.yml")),
            2);
  EXPECT_NE(err_.find("no marker"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "none.yml"));
}

TEST_F(SurfaceCli, TouchWithSurfaceAndWidgetsReportsSurfacePositionAndPress) {
  const std::string seq = Path("seq");
  ASSERT_EQ(Run("synth-thermal --out " + seq + " --material cardboard --frames 250 --seed 3 " +
                "--prior-prints 0"),
            0)
      << err_;
  const nlohmann::json gt = nlohmann::json::parse(Slurp(fs::path(seq) / "gt.json"));
  const nlohmann::json meta = nlohmann::json::parse(Slurp(fs::path(seq) / "meta.json"));
  ASSERT_EQ(gt["touches"].size(), 1u);
  const cv::Point2d touch_mm(gt["touches"][0]["surface_mm"][0], gt["touches"][0]["surface_mm"][1]);
  const cv::Point2d touch_px(gt["touches"][0]["px"][0], gt["touches"][0]["px"][1]);
  const double mm_per_px = meta["mm_per_px"];
  // The simulator's camera looks straight down: a pinhole with f = 100 px at 100 * mm_per_px
  // mm, its principal point over the surface point the image centre shows.
  SurfaceMapping mapping;
  mapping.thermal.image_size = {160, 120};
  mapping.thermal.camera_matrix = cv::Matx33d(100, 0, 79.5, 0, 100, 59.5, 0, 0, 1);
  const cv::Point2d centre_mm = touch_mm - (touch_px - cv::Point2d(79.5, 59.5)) * mm_per_px;
  mapping.surface_to_thermal = LookAtSurface(centre_mm, 100 * mm_per_px, 0, 0, 0);
  mapping.plane_mm = {-1000, -1000, 2000, 2000};
  WriteFileAtomically(Path("surface.yml"), SurfaceMappingYaml(mapping));
  const WidgetLayout layout{
      "test",
      {{"under", "button", {touch_mm.x - 10, touch_mm.y - 10, 20, 20}, "U"},
       {"beside", "button", {touch_mm.x + 10, touch_mm.y - 10, 20, 20}, "B"}}};
  WriteFileAtomically(Path("layout.json"), WidgetLayoutToJson(layout));
  ASSERT_EQ(Run("touch --thermal " + seq + " --json --surface " + Path("surface.yml") +
                " --widgets " + Path("layout.json")),
            0)
      << err_;
  const auto lines = JsonLines(out_);
  ASSERT_EQ(lines.size(), 2u) << out_;
  EXPECT_EQ(lines[0]["event"], "touch");
  ASSERT_TRUE(lines[0].contains("surface_mm")) << out_;
  EXPECT_LT(std::hypot(lines[0]["surface_mm"][0].get<double>() - touch_mm.x,
                       lines[0]["surface_mm"][1].get<double>() - touch_mm.y),
            1.5)
      << out_;
  EXPECT_EQ(lines[1]["event"], "press");
  EXPECT_EQ(lines[1]["widget"], "under");
  EXPECT_EQ(lines[1]["t"], lines[0]["t"]);
  // Without widgets: the touch line alone, still with surface_mm.
  ASSERT_EQ(Run("touch --thermal " + seq + " --json --surface " + Path("surface.yml")), 0) << err_;
  ASSERT_EQ(JsonLines(out_).size(), 1u);
  EXPECT_TRUE(JsonLines(out_)[0].contains("surface_mm"));
  // Widgets without a surface, and a malformed layout, are one error line each.
  EXPECT_EQ(Run("touch --thermal " + seq + " --widgets " + Path("layout.json")), 2);
  EXPECT_NE(err_.find("--widgets needs --surface"), std::string::npos) << err_;
  std::ofstream(Path("bad.json"))
      << R"({"widgets":[{"id":"a","kind":"knob","rect_mm":[0,0,1,1]}]})";
  EXPECT_EQ(Run("touch --thermal " + seq + " --surface " + Path("surface.yml") + " --widgets " +
                Path("bad.json")),
            2);
  EXPECT_NE(err_.find("bad.json"), std::string::npos) << err_;
  EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
}

}  // namespace
}  // namespace handar
