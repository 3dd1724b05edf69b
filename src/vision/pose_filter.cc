#include "vision/pose_filter.h"

#include <algorithm>
#include <cmath>

namespace handar {
namespace {

// Rotation vector of a rotation (log map) and back (exp map).
Eigen::Vector3d Log(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd a(q);
  return a.angle() * a.axis();
}

Eigen::Quaterniond Exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (!(angle > 1e-15)) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle));
}

}  // namespace

PoseFilter::PoseFilter(const PoseFilterParams& params,
                       const std::array<Eigen::Vector3d, kPoints>& points, double focal_px)
    : params_(params), points_(points), focal_px_(focal_px) {}

double PoseFilter::Discrepancy(const Eigen::Matrix3d& ra, const Eigen::Vector3d& ta,
                               const Eigen::Matrix3d& rb, const Eigen::Vector3d& tb) const {
  double sum = 0;
  for (const Eigen::Vector3d& p : points_) {
    const Eigen::Vector3d a = ra * p + ta, b = rb * p + tb;
    if (!(a.z() > 1e-9 && b.z() > 1e-9)) return 1e9;  // behind the camera: a jump
    sum += (a.head<2>() / a.z() - b.head<2>() / b.z()).squaredNorm();
  }
  return focal_px_ * std::sqrt(sum / kPoints);
}

bool PoseFilter::PredictRotation(double t, Eigen::Quaterniond* rotation) const {
  if (!started_) return false;
  *rotation = rotation_;
  if (params_.predict && t > t_) *rotation = (Exp(angular_velocity_ * (t - t_)) * rotation_).normalized();
  return true;
}

void PoseFilter::Filter(double t, const Eigen::Matrix3d& rotation,
                        const Eigen::Vector3d& translation, Eigen::Matrix3d* filtered_rotation,
                        Eigen::Vector3d* filtered_translation) {
  const Eigen::Quaterniond measured(rotation);
  const double dt = t - t_;
  if (!started_ || !(dt > 0)) {
    if (!started_) {
      started_ = true;
      t_ = t;
      rotation_ = measured.normalized();
      translation_ = translation;
      angular_velocity_.setZero();
      velocity_.setZero();
      discrepancy_px_ = 0;
    }
    *filtered_rotation = rotation_.toRotationMatrix();
    *filtered_translation = translation_;
    return;
  }
  t_ = t;
  Eigen::Quaterniond predicted = rotation_;
  Eigen::Vector3d predicted_t = translation_;
  if (params_.predict) {
    predicted = (Exp(angular_velocity_ * dt) * rotation_).normalized();
    predicted_t += velocity_ * dt;
  }
  const Eigen::Matrix3d predicted_r = predicted.toRotationMatrix();
  discrepancy_px_ = Discrepancy(predicted_r, predicted_t, rotation, translation);
  // One Euro gain, with the image discrepancy as the speed; the velocity gain of a
  // critically damped alpha-beta filter (Benedict-Bordner) for that position gain.
  const double d = std::min(discrepancy_px_, 1e4);
  const double cutoff = params_.min_cutoff_hz + params_.beta_per_px2 * d * d;
  const double tau = 1.0 / (2 * M_PI * cutoff);
  const double alpha = 1.0 / (1.0 + tau / dt);
  const double gain_velocity = params_.predict ? alpha * alpha / (2 - alpha) : 0;
  Eigen::Quaterniond residual = measured * predicted.conjugate();
  if (residual.w() < 0) residual.coeffs() = -residual.coeffs();  // the short way round
  const Eigen::Vector3d w = Log(residual);
  const Eigen::Vector3d r = translation - predicted_t;
  rotation_ = (Exp(alpha * w) * predicted).normalized();
  translation_ = predicted_t + alpha * r;
  angular_velocity_ += gain_velocity * w / dt;
  velocity_ += gain_velocity * r / dt;
  *filtered_rotation = rotation_.toRotationMatrix();
  *filtered_translation = translation_;
}

}  // namespace handar
