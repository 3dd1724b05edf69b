// The renderer's camera against OpenCV's pinhole model: what cv::projectPoints puts at
// pixel (u, v) the renderer draws at pixel (u, v), within 0.5 px, for off-centre
// principal points, fx != fy, tilted surfaces and several image sizes; and the read
// back depth is the distance along the optical axis.
#include "render/camera.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/errors.h"
#include "test_scenes.h"

namespace handar {
namespace {

using testing::DrawnCentroid;
using testing::EmissiveMaterial;
using testing::Offscreen;
using testing::SquareModel;

// The pixels whose centres lie inside the polygon cv::projectPoints makes of the
// square's corners: GL's rasterisation rule applied to OpenCV's projection, so the
// drawn pixels and these agree exactly when the two cameras agree.
cv::Mat ProjectedMask(const CameraIntrinsics& k, const cv::Vec3d& rvec, const cv::Vec3d& tvec,
                      double size) {
  const float h = static_cast<float>(size / 2);
  const std::vector<cv::Point3f> corners = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  std::vector<cv::Point2f> image;
  cv::projectPoints(corners, rvec, tvec, cv::Matx33d(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1),
                    cv::noArray(), image);
  cv::Mat mask(k.height, k.width, CV_8UC3, cv::Scalar::all(0));
  const cv::Rect box = cv::boundingRect(image) & cv::Rect(0, 0, k.width, k.height);
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x)
      if (cv::pointPolygonTest(image, cv::Point2f(x, y), false) > 0)
        mask.at<cv::Vec3b>(y, x) = cv::Vec3b(255, 255, 255);
  return mask;
}

TEST(Camera, DrawnSquaresLandWhereProjectPointsPutsThem) {
  const CameraIntrinsics cameras[] = {{600, 600, 319.5, 239.5, 640, 480},
                                      {520, 610, 301.3, 262.8, 640, 480},
                                      {900, 900, 655.2, 351.7, 1280, 720}};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  double worst = 0;
  for (const CameraIntrinsics& k : cameras) {
    Offscreen offscreen({k.width, k.height});
    offscreen.renderer->SetCamera(k, 0.05, 10);
    const GltfModel square = SquareModel(0.04, EmissiveMaterial({4, 4, 4}));
    const auto gpu = offscreen.renderer->Upload(square);
    const ModelPose pose(square);
    for (int trial = 0; trial < 12; ++trial) {
      const cv::Vec3d rvec(0.5 * unit(rng), 0.5 * unit(rng), 0.3 * unit(rng));
      const double z = 0.6 + 0.3 * unit(rng);
      const cv::Vec3d tvec(0.35 * z * unit(rng), 0.25 * z * unit(rng), z);
      offscreen.renderer->BeginFrame(cv::Mat());
      offscreen.renderer->DrawModel(*gpu, pose, PoseMatrix(rvec, tvec));
      offscreen.renderer->EndFrame();
      cv::Mat frame;
      offscreen.renderer->ReadColor(&frame);
      int count = 0;
      const cv::Point2d drawn = DrawnCentroid(frame, cv::Vec3b(0, 0, 0), 20, &count);
      const cv::Mat expected_mask = ProjectedMask(k, rvec, tvec, 0.04);
      const cv::Point2d expected = DrawnCentroid(expected_mask, cv::Vec3b(0, 0, 0), 20);
      cv::Mat drawn_mask = frame > 20, differ;
      cv::bitwise_xor(drawn_mask, expected_mask, differ);
      cv::extractChannel(differ, differ, 0);
      // Only pixels whose centre lies on an edge (to float precision) may disagree.
      EXPECT_LE(cv::countNonZero(differ), 4) << "trial " << trial;
      ASSERT_GT(count, 50) << "trial " << trial;
      const double error = cv::norm(drawn - expected);
      worst = std::max(worst, error);
      EXPECT_LT(error, 0.5) << "camera fx=" << k.fx << " trial " << trial << ": drawn " << drawn
                            << ", projectPoints " << expected;
    }
  }
  RecordProperty("worst_error_px", std::to_string(worst));
  std::cout << "projection: worst centroid error " << worst << " px\n";
}

TEST(Camera, OverlayPointsLandOnTheirPixel) {
  Offscreen offscreen({320, 240});
  for (const cv::Point2f p :
       {cv::Point2f(10, 10), cv::Point2f(100.25f, 57.5f), cv::Point2f(300.75f, 229.1f)}) {
    Overlay overlay;
    overlay.AddPoint(p, 3.0f, cv::Scalar(255, 255, 255));
    offscreen.renderer->BeginFrame(cv::Mat());
    offscreen.renderer->DrawOverlay(overlay);
    offscreen.renderer->EndFrame();
    cv::Mat frame;
    offscreen.renderer->ReadColor(&frame);
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    const cv::Moments m = cv::moments(grey);  // coverage-weighted: sub-pixel exact
    EXPECT_NEAR(m.m10 / m.m00, p.x, 0.1);
    EXPECT_NEAR(m.m01 / m.m00, p.y, 0.1);
  }
}

TEST(Camera, DepthIsDistanceAlongTheOpticalAxis) {
  Offscreen offscreen({160, 120});
  const CameraIntrinsics k{150, 150, 79.5, 59.5, 160, 120};
  offscreen.renderer->SetCamera(k, 0.1, 5);
  const GltfModel square = SquareModel(0.5, EmissiveMaterial({1, 1, 1}));
  const auto gpu = offscreen.renderer->Upload(square);
  offscreen.renderer->BeginFrame(cv::Mat());
  offscreen.renderer->DrawModel(*gpu, ModelPose(square), PoseMatrix({0, 0, 0}, {0, 0, 1.25}));
  offscreen.renderer->EndFrame();
  cv::Mat depth;
  offscreen.renderer->ReadDepth(&depth);
  EXPECT_NEAR(depth.at<float>(60, 80), 1.25, 1e-3);
  EXPECT_EQ(depth.at<float>(0, 0), 0.0f);  // background
}

TEST(Camera, RejectsBadIntrinsicsAndPlanes) {
  EXPECT_THROW(ProjectionFromIntrinsics({0, 500, 320, 240, 640, 480}, 0.1, 10), Error);
  EXPECT_THROW(ProjectionFromIntrinsics({500, 500, 320, 240, 0, 480}, 0.1, 10), Error);
  EXPECT_THROW(ProjectionFromIntrinsics({}, 1.0, 0.5), Error);
}

TEST(Camera, ZeroSizeViewportIsAClearError) {
  try {
    CreateOsmesaContext({0, 480});
    FAIL() << "a 0x480 context was created";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("0x480"), std::string::npos) << e.what();
  }
  Offscreen offscreen({64, 64});
  EXPECT_THROW(offscreen.context->Resize({64, 0}), Error);
  EXPECT_EQ(offscreen.context->size(), cv::Size(64, 64));  // unchanged after the failure
}

}  // namespace
}  // namespace handar
