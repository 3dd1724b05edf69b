// Smoothing of the hand pose over frames: a constant-velocity (alpha-beta) filter on the
// rigid motion whose gain follows the One Euro idea (Casiez et al., CHI 2012) with the
// speed measured in the image. Each frame the previous pose is carried forward by its
// velocity; the gain toward the measured pose rises with the squared RMS distance, in
// pixels, between the model's points projected under the prediction and under the
// measurement. A still hand (a discrepancy of the points' noise, under a pixel) is held
// by the cut-off at rest; a hand that moves steadily is predicted, so it is not trailed;
// a sudden turn or stop moves the projections by pixels and the gain goes to one.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace handar {

struct PoseFilterParams {
  double min_cutoff_hz = 1.0;  // cut-off for a pose the prediction explains
  double beta_per_px2 = 0.3;   // cut-off growth per squared pixel of discrepancy (Hz/px^2)
  bool predict = true;         // carry the pose forward by its velocity (else a plain low-pass)
};

class PoseFilter {
 public:
  static constexpr int kPoints = 6;
  PoseFilter() = default;
  // `points`: model points (mm, hand frame) whose projections measure the discrepancy;
  // `focal_px` turns normalised image units into pixels.
  PoseFilter(const PoseFilterParams& params, const std::array<Eigen::Vector3d, kPoints>& points,
             double focal_px);

  void Reset() { started_ = false; }

  // The measured pose at time t (seconds, increasing) in, the filtered pose out. A
  // repeated or earlier t gives the last filtered pose.
  void Filter(double t, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
              Eigen::Matrix3d* filtered_rotation, Eigen::Vector3d* filtered_translation);

  double last_discrepancy_px() const { return discrepancy_px_; }

  // The filtered rotation carried forward to time t by its angular velocity (as it stands
  // without prediction); false before the first pose.
  bool PredictRotation(double t, Eigen::Quaterniond* rotation) const;

 private:
  double Discrepancy(const Eigen::Matrix3d& ra, const Eigen::Vector3d& ta,
                     const Eigen::Matrix3d& rb, const Eigen::Vector3d& tb) const;

  PoseFilterParams params_;
  std::array<Eigen::Vector3d, kPoints> points_{};
  double focal_px_ = 1;
  bool started_ = false;
  double t_ = 0;
  Eigen::Quaterniond rotation_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_ = Eigen::Vector3d::Zero();  // rad/s, camera frame
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();          // mm/s
  double discrepancy_px_ = 0;
};

}  // namespace handar
