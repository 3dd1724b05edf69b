// calibrate-hand's core on synthetic views: a known hand layout lying palm down on a
// 9x6 board, seen by four cameras; projected board corners and fingertips (with 0.3 px
// noise) give back the layout.
#include "vision/hand_calibration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <random>

#include "core/errors.h"
#include "tests/vision/pose_test_util.h"

namespace handar {
namespace {

// Camera `k` of four looking down at the board centre from different sides.
void ViewPose(int k, cv::Vec3d* rvec, cv::Vec3d* tvec) {
  const Eigen::Vector3d target(100, 62.5, 0);
  const double angle = k * M_PI / 2 + 0.3, tilt = 0.35 + 0.08 * k;
  const Eigen::Vector3d eye =
      target + 450 * Eigen::Vector3d(std::sin(tilt) * std::cos(angle),
                                     std::sin(tilt) * std::sin(angle), -std::cos(tilt));
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX().cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  cv::Matx33d r;
  for (int j = 0; j < 3; ++j) r(0, j) = x[j], r(1, j) = y[j], r(2, j) = z[j];
  cv::Rodrigues(r, *rvec);
  const cv::Vec3d e(eye.x(), eye.y(), eye.z());
  *tvec = -(r * e);
}

TEST(HandCalibration, RecoversAKnownLayoutFromSyntheticViews) {
  const HandModel truth = testing::TipAlignedModel();
  const CameraModel camera = testing::TestCamera(700);
  const BoardSpec board{{9, 6}, 25.0};
  // The hand in the board frame: palm down (hand z = board +z, into the board), turned
  // 20 degrees in the plane, 9 mm above the board surface (toward the camera).
  const Eigen::Matrix3d hand_to_board =
      Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d palm_in_board(100, 60, -9);
  std::vector<cv::Point3d> points;
  for (const auto& tip : truth.fingertips) {
    const Eigen::Vector3d p = hand_to_board * tip + palm_in_board;
    points.emplace_back(p.x(), p.y(), p.z());
  }
  points.emplace_back(palm_in_board.x(), palm_in_board.y(), palm_in_board.z());
  const std::vector<cv::Point3f> corners = BoardCorners(board);
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0, 0.3f);
  std::vector<HandCalibrationView> views;
  for (int k = 0; k < 4; ++k) {
    cv::Vec3d rvec, tvec;
    ViewPose(k, &rvec, &tvec);
    HandCalibrationView view;
    std::vector<cv::Point2f> px;
    cv::projectPoints(corners, rvec, tvec, camera.camera_matrix, camera.distortion, px);
    for (auto& p : px) p += cv::Point2f(noise(rng), noise(rng));
    view.board_corners = px;
    std::vector<cv::Point2d> hand_px;
    cv::projectPoints(points, rvec, tvec, camera.camera_matrix, camera.distortion, hand_px);
    for (int i = 0; i < 5; ++i)
      view.fingertips[i] = cv::Point2f(hand_px[i]) + cv::Point2f(noise(rng), noise(rng));
    view.palm_center = cv::Point2f(hand_px[5]) + cv::Point2f(noise(rng), noise(rng));
    for (const auto& p : hand_px) ASSERT_TRUE(p.x > 0 && p.y > 0 && p.x < 640 && p.y < 480);
    views.push_back(view);
  }
  const HandCalibrationResult result = CalibrateHand(camera, board, views);
  for (int i = 0; i < 5; ++i)
    EXPECT_LT((result.model.fingertips[i] - truth.fingertips[i]).norm(), 2.0)
        << i << ": " << result.model.fingertips[i].transpose();
  EXPECT_LT(result.reproj_px, 1.0);
  EXPECT_THROW(CalibrateHand(camera, board, {views[0]}), Error);
  EXPECT_THROW(CalibrateHand(camera, board, {views[0], views[0]}), Error);
}

}  // namespace
}  // namespace handar
