#include "vision/hand_calibration.h"

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/errors.h"

namespace handar {
namespace {

struct Ray {
  Eigen::Vector3d origin, direction;  // board frame
};

// The point nearest (least squares) to all rays; false when they are close to parallel.
bool NearestPoint(const std::vector<Ray>& rays, Eigen::Vector3d* point, double* rms) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Ray& r : rays) {
    const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - r.direction * r.direction.transpose();
    a += m;
    b += m * r.origin;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(a);
  // Smallest eigenvalue ~ n sin^2(angle between rays): below ~2 degrees the depth is unknown.
  if (eigen.eigenvalues()[0] < 1e-3) return false;
  *point = a.ldlt().solve(b);
  double sum = 0;
  for (const Ray& r : rays) {
    const Eigen::Vector3d d = *point - r.origin;
    sum += (d - d.dot(r.direction) * r.direction).squaredNorm();
  }
  *rms = std::sqrt(sum / static_cast<double>(rays.size()));
  return true;
}

}  // namespace

HandCalibrationResult CalibrateHand(const CameraModel& camera, const BoardSpec& board,
                                    const std::vector<HandCalibrationView>& views) {
  if (views.size() < 2)
    throw InputError("hand calibration needs at least two views with the board and the hand");
  const std::vector<cv::Point3f> corners = BoardCorners(board);
  std::array<std::vector<Ray>, 6> rays;
  std::vector<cv::Vec3d> rvecs, tvecs;
  double camera_side = 0;  // sign of the camera centres' board z
  for (const HandCalibrationView& view : views) {
    if (view.board_corners.size() != corners.size())
      throw InputError("a view's board has " + std::to_string(view.board_corners.size()) +
                       " corners, not " + std::to_string(corners.size()));
    cv::Vec3d rvec, tvec;
    cv::solvePnP(corners, view.board_corners, camera.camera_matrix, camera.distortion, rvec, tvec);
    rvecs.push_back(rvec);
    tvecs.push_back(tvec);
    cv::Matx33d rc;
    cv::Rodrigues(rvec, rc);
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    cv::cv2eigen(rc, r);
    cv::cv2eigen(tvec, t);
    const Eigen::Vector3d centre = -r.transpose() * t;
    camera_side += centre.z();
    std::vector<cv::Point2f> pixels(view.fingertips.begin(), view.fingertips.end()), normalized;
    pixels.push_back(view.palm_center);
    cv::undistortPoints(pixels, normalized, camera.camera_matrix, camera.distortion);
    for (int i = 0; i < 6; ++i) {
      const Eigen::Vector3d d(normalized[i].x, normalized[i].y, 1.0);
      rays[i].push_back({centre, (r.transpose() * d).normalized()});
    }
  }
  HandCalibrationResult result;
  std::array<Eigen::Vector3d, 6> points;
  for (int i = 0; i < 6; ++i)
    if (!NearestPoint(rays[i], &points[i], &result.ray_residual_mm[i]))
      throw InputError(
          "the views are too alike to triangulate the hand: move the camera between views");
  // The palm rests on the board, so its normal points into the board, away from the camera.
  const Eigen::Vector3d palm_normal(0, 0, camera_side < 0 ? 1.0 : -1.0);
  std::array<Eigen::Vector3d, 5> tips;
  for (int i = 0; i < 5; ++i) tips[i] = points[i];
  result.model = HandModelFromPoints(
      tips, points[5], palm_normal,
      "calibrate-hand: triangulated from " + std::to_string(views.size()) + " views on the board");
  // Reprojection of the triangulated points (board frame) in every view.
  std::vector<cv::Point3d> object;
  for (const auto& p : points) object.emplace_back(p.x(), p.y(), p.z());
  double sum = 0;
  int n = 0;
  for (size_t v = 0; v < views.size(); ++v) {
    std::vector<cv::Point2d> projected;
    cv::projectPoints(object, rvecs[v], tvecs[v], camera.camera_matrix, camera.distortion,
                      projected);
    for (int i = 0; i < 6; ++i) {
      const cv::Point2d seen =
          i < 5 ? cv::Point2d(views[v].fingertips[i]) : cv::Point2d(views[v].palm_center);
      const cv::Point2d d = projected[i] - seen;
      sum += d.dot(d);
      ++n;
    }
  }
  result.reproj_px = std::sqrt(sum / n);
  return result;
}

}  // namespace handar
