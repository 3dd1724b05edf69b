// Exact synthetic correspondences for the pose tests: the hand model projected by
// cv::projectPoints under known poses and cameras, with seeded noise and outliers.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <opencv2/calib3d.hpp>
#include <random>

#include "core/paths.h"
#include "vision/camera_model.h"
#include "vision/hand_model.h"
#include "vision/hand_pose.h"

namespace handar::testing {

inline CameraModel TestCamera(double f = 600, cv::Size size = {640, 480}) {
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(f, 0, size.width / 2.0 - 0.5, 0, f, size.height / 2.0 - 0.5,
                                     0, 0, 1);
  camera.image_size = size;
  return camera;
}

inline HandModel DefaultModel() { return LoadHandModel(DataPath(kDefaultHandModel)); }

// An adult left hand whose y axis points at the middle fingertip, as the layouts that
// calibrate-hand measures do.
inline HandModel TipAlignedModel() {
  HandModel model;
  model.fingertips = {Eigen::Vector3d(-72, 45, 15), Eigen::Vector3d(-27, 117, 0),
                      Eigen::Vector3d(0, 128, 0), Eigen::Vector3d(24, 118, 0),
                      Eigen::Vector3d(48, 92, 0)};
  return model;
}

// A pose whose palm faces the camera (or its back, when `palm_faces_camera` is false),
// tilted up to `max_tilt_deg` and turned in the image plane, at `distance_mm`.
inline void RandomPose(std::mt19937* rng, double max_tilt_deg, double distance_mm,
                       bool palm_faces_camera, cv::Vec3d* rvec, cv::Vec3d* tvec) {
  std::uniform_real_distribution<double> tilt(-max_tilt_deg, max_tilt_deg), roll(-60, 60),
      offset(-0.15, 0.15);
  const double d2r = M_PI / 180;
  // Palm toward the camera: hand z = -camera z, hand y = image up.
  Eigen::Matrix3d base;
  base << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  if (!palm_faces_camera) base = base * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY());
  const Eigen::Matrix3d r = Eigen::AngleAxisd(roll(*rng) * d2r, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(tilt(*rng) * d2r, Eigen::Vector3d::UnitX()) *
                            Eigen::AngleAxisd(tilt(*rng) * d2r, Eigen::Vector3d::UnitY()) * base;
  cv::Matx33d rc;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rc(i, j) = r(i, j);
  cv::Rodrigues(rc, *rvec);
  *tvec = {offset(*rng) * distance_mm, offset(*rng) * distance_mm, distance_mm};
}

// Projections of the model's six points, plus Gaussian noise of `noise_px`.
inline PoseObservation Observe(const HandModel& model, const CameraModel& camera,
                               const cv::Vec3d& rvec, const cv::Vec3d& tvec, double noise_px,
                               std::mt19937* rng) {
  std::vector<cv::Point3d> object;
  for (const auto& p : model.fingertips) object.emplace_back(p.x(), p.y(), p.z());
  object.emplace_back(model.palm_center.x(), model.palm_center.y(), model.palm_center.z());
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, rvec, tvec, camera.camera_matrix, camera.distortion, image);
  std::normal_distribution<double> noise(0, noise_px);
  PoseObservation obs;
  for (int i = 0; i < kPosePoints; ++i) {
    obs.points[i] = cv::Point2f(static_cast<float>(image[i].x + (noise_px > 0 ? noise(*rng) : 0)),
                                static_cast<float>(image[i].y + (noise_px > 0 ? noise(*rng) : 0)));
    obs.present[i] = true;
  }
  return obs;
}

inline double RotationErrorDeg(const cv::Vec3d& a, const cv::Vec3d& b) {
  cv::Matx33d ra, rb;
  cv::Rodrigues(a, ra);
  cv::Rodrigues(b, rb);
  const cv::Matx33d d = ra.t() * rb;
  const double c = std::clamp((cv::trace(d) - 1) / 2, -1.0, 1.0);
  return std::acos(c) * 180 / M_PI;
}

}  // namespace handar::testing
