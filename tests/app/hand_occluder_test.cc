// The hands' depth for occlusion (app/hand_occluder.h) on hand regions whose depth is
// known by construction: a hand facing the camera at the distance its palm gives, the
// marker on its palm plane or its relief, a wider hand taking the marker's place, a
// curled finger, the soft edge.
#include "app/hand_occluder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace handar {
namespace {

CameraModel Camera() {
  CameraModel c;
  c.camera_matrix = cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  c.image_size = {640, 480};
  return c;
}

// A round hand region of `radius` px around `centre`, its palm the same disc.
Hand Disc(cv::Point2f centre, float radius) {
  Hand h;
  cv::ellipse2Poly(cv::Point(cvRound(centre.x), cvRound(centre.y)),
                   cv::Size(cvRound(radius), cvRound(radius)), 0, 0, 360, 5, h.contour);
  h.bbox = cv::boundingRect(h.contour);
  h.palm_center = centre;
  h.palm_radius = radius;
  h.wrist_direction = {0, 1};
  return h;
}

// Palm toward the camera, fingers up: hand x → image right, y → up, z → the camera.
const cv::Vec3d kFacing(M_PI, 0, 0);

TEST(HandOccluder, AHandFacingTheCameraLiesWhereItsPalmSizeSays) {
  HandOccluderParams params;
  params.soft_edge_px = 2;
  HandOccluder occluder(params);
  const std::vector<Hand> hands = {Disc({320, 240}, 50)};
  occluder.Build(hands, nullptr, std::nullopt, Camera());
  // f R_mm / R_px with the default palm radius.
  EXPECT_NEAR(occluder.depth().at<float>(240, 320), 600 * params.palm_radius_mm / 50, 1e-3);
  EXPECT_EQ(occluder.depth().at<float>(240, 380), 0);  // off the hand
  EXPECT_EQ(occluder.coverage().at<uchar>(240, 320), 255);
  EXPECT_EQ(occluder.coverage().at<uchar>(240, 380), 0);
  const uchar edge = occluder.coverage().at<uchar>(240, 369);  // on the border
  EXPECT_GT(edge, 0);
  EXPECT_LT(edge, 255);
}

TEST(HandOccluder, TheMarkerLiesOnItsPalmPlaneJustBehindTheSkin) {
  HandOccluderParams params;
  HandOccluder occluder(params);  // no relief: the flat palm
  const std::vector<Hand> hands = {Disc({320, 240}, 60)};
  HandOccluder::Plane plane{kFacing, {0, 0, 500}, 20, true};
  occluder.Build(hands, &hands[0], plane, Camera());
  // Fronto-parallel: the skin at 480 mm, the depth 1 mm behind it everywhere.
  EXPECT_NEAR(occluder.depth().at<float>(240, 320), 481, 1e-3);
  EXPECT_NEAR(occluder.depth().at<float>(200, 350), 481, 1e-3);

  // Turned 40 degrees about the image's vertical: each pixel's ray meets the plane.
  const cv::Vec3d turned = [] {
    cv::Matx33d facing, tilt;
    cv::Rodrigues(kFacing, facing);
    cv::Rodrigues(cv::Vec3d(0, 40 * M_PI / 180, 0), tilt);
    cv::Vec3d r;
    cv::Rodrigues(tilt * facing, r);
    return r;
  }();
  plane.rvec = turned;
  occluder.Build(hands, &hands[0], plane, Camera());
  cv::Matx33d r;
  cv::Rodrigues(turned, r);
  const cv::Vec3d n(r(0, 2), r(1, 2), r(2, 2));
  for (const cv::Point p : {cv::Point(300, 230), cv::Point(350, 270)}) {
    const cv::Vec3d ray((p.x - 319.5) / 600, (p.y - 239.5) / 600, 1);
    const double expected = (n.dot(plane.tvec) + 20 - 1) / n.dot(ray);
    EXPECT_NEAR(occluder.depth().at<float>(p), expected, 1e-2) << p;
  }
}

TEST(HandOccluder, TheMarkerLiesOnTheHandsReliefWhenGivenOne) {
  PalmRelief relief = MakePalmRelief(HandSide::kLeft);
  const float centre_height = relief.At(0, 0);
  // The palm's skin stands about 22 mm above the hand frame's origin; the thumb's mound
  // higher.
  EXPECT_NEAR(centre_height, 22, 4);
  EXPECT_GT(relief.At(relief.knuckles[0].x, relief.knuckles[0].y), centre_height);
  HandOccluder occluder(HandOccluderParams(), relief);
  // A region wide enough to hold every finger (none curled), its palm 48 px (40 mm).
  std::vector<Hand> hands = {Disc({320, 240}, 200)};
  hands[0].palm_radius = 48;
  occluder.Build(hands, &hands[0], HandOccluder::Plane{kFacing, {0, 0, 500}, 22, true},
                 Camera());
  EXPECT_NEAR(occluder.depth().at<float>(240, 320), 500 - centre_height + 1, 0.5);
}

TEST(HandOccluder, AWiderHandOverThePalmIsANearerHand) {
  HandOccluderParams params;
  HandOccluder occluder(params);
  const HandOccluder::Plane measured{kFacing, {0, 0, 500}, 20, true};
  const std::vector<Hand> marker = {Disc({320, 240}, 50)};
  occluder.Build(marker, &marker[0], measured, Camera());
  // The marker's palm in mm, learnt from the measured frame: 50 px at 500 mm.
  const double learnt = occluder.palm_radius_mm();
  EXPECT_GT(learnt, params.palm_radius_mm);
  // A held pose, and a hand twice as wide over the palm centre: it is nearer, at the
  // distance its own palm gives.
  HandOccluder::Plane held = measured;
  held.measured = false;
  const std::vector<Hand> wider = {Disc({330, 250}, 100)};
  occluder.Build(wider, nullptr, held, Camera());
  EXPECT_NEAR(occluder.depth().at<float>(250, 330), 600 * learnt / 100, 1e-2);
  // One as wide as the marker is the marker.
  const std::vector<Hand> same = {Disc({322, 241}, 52)};
  occluder.Build(same, nullptr, held, Camera());
  EXPECT_NEAR(occluder.depth().at<float>(241, 322), 481, 1e-3);
}

TEST(HandOccluder, AFingerMissingFromTheImageCurlsOverThePalm) {
  PalmRelief relief = MakePalmRelief(HandSide::kLeft);
  HandOccluderParams params;
  HandOccluder occluder(params, relief);
  const CameraModel camera = Camera();
  // A hand frame 500 mm away facing the camera: the hand's region is a disc reaching
  // just past the knuckles (no finger shows), so every finger is curled up over it.
  const HandOccluder::Plane plane{kFacing, {0, 0, 500}, 22, true};
  const float palm_px = static_cast<float>(600 * 40 / 500.0);
  std::vector<Hand> fist = {Disc({319.5f, 239.5f}, 1.6f * palm_px)};
  fist[0].palm_radius = palm_px;
  occluder.Build(fist, &fist[0], plane, camera);
  // Over the middle finger's knuckle: the curl, nearer than the skin.
  const cv::Point3d k = relief.knuckles[2];
  const cv::Point curl(cvRound(319.5 + 600 * k.x / 500), cvRound(239.5 - 600 * k.y / 500));
  EXPECT_NEAR(occluder.depth().at<float>(curl), 500 - 22 - params.curled_height_mm, 0.5);
  // The palm centre stays on the relief.
  EXPECT_NEAR(occluder.depth().at<float>(240, 320), 500 - relief.At(0, 0) + 1, 0.5);
}

TEST(HandOccluder, DisabledGivesNothing) {
  HandOccluderParams params;
  params.enabled = false;
  HandOccluder occluder(params);
  const std::vector<Hand> hands = {Disc({320, 240}, 50)};
  occluder.Build(hands, nullptr, std::nullopt, Camera());
  EXPECT_EQ(cv::countNonZero(occluder.depth()), 0);
  EXPECT_EQ(cv::countNonZero(occluder.coverage()), 0);
}

}  // namespace
}  // namespace handar
