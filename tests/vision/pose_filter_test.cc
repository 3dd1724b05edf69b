// PoseFilter on known motions: steady motion predicted without lag, a still pose's noise
// held down, a jump followed at once, and the plain low-pass trailing steady motion.
#include "vision/pose_filter.h"

#include <gtest/gtest.h>

#include <random>

namespace handar {
namespace {

std::array<Eigen::Vector3d, PoseFilter::kPoints> HandPoints() {
  return {Eigen::Vector3d(-80, 45, 50),  Eigen::Vector3d(-23, 126, -5),
          Eigen::Vector3d(18, 132, -13), Eigen::Vector3d(61, 109, -8),
          Eigen::Vector3d(86, 73, 0),    Eigen::Vector3d(0, 0, 0)};
}

// A palm facing the camera at 450 mm, turning about the camera's y axis at `rad_per_s`
// and drifting along x at `mm_per_s`.
void Motion(double t, double rad_per_s, double mm_per_s, Eigen::Matrix3d* r, Eigen::Vector3d* x) {
  Eigen::Matrix3d facing;
  facing << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  *r = Eigen::AngleAxisd(rad_per_s * t, Eigen::Vector3d::UnitY()).toRotationMatrix() * facing;
  *x = Eigen::Vector3d(-100 + mm_per_s * t, 10, 450);
}

double AngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::Quaterniond(a).angularDistance(Eigen::Quaterniond(b)) * 180 / M_PI;
}

TEST(PoseFilter, SteadyMotionIsPredictedNotTrailed) {
  PoseFilter filter(PoseFilterParams{}, HandPoints(), 600);
  double worst_mm = 0, worst_deg = 0;
  for (int f = 0; f < 60; ++f) {
    Eigen::Matrix3d r, out_r;
    Eigen::Vector3d x, out_x;
    Motion(f / 30.0, 1.0, 300, &r, &x);  // 57 deg/s, 300 mm/s: 10 mm and 1.9 deg per frame
    filter.Filter(f / 30.0, r, x, &out_r, &out_x);
    if (f < 30) continue;
    worst_mm = std::max(worst_mm, (out_x - x).norm());
    worst_deg = std::max(worst_deg, AngleDeg(out_r, r));
  }
  EXPECT_LT(worst_mm, 0.5);
  EXPECT_LT(worst_deg, 0.05);
}

TEST(PoseFilter, ThePlainLowPassTrailsSteadyMotion) {
  PoseFilterParams params;
  params.predict = false;
  PoseFilter filter(params, HandPoints(), 600);
  double last_mm = 0;
  for (int f = 0; f < 60; ++f) {
    Eigen::Matrix3d r, out_r;
    Eigen::Vector3d x, out_x;
    Motion(f / 30.0, 0.2, 60, &r, &x);  // 2 mm per frame
    filter.Filter(f / 30.0, r, x, &out_r, &out_x);
    last_mm = (out_x - x).norm();
  }
  EXPECT_GT(last_mm, 1.0);  // behind by more than half a frame's motion
}

TEST(PoseFilter, AStillPosesNoiseIsHeldDown) {
  PoseFilter filter(PoseFilterParams{}, HandPoints(), 600);
  std::mt19937 rng(3);
  std::normal_distribution<double> angle(0, 0.004), shift(0, 0.5);  // ~0.2 deg, 0.5 mm
  Eigen::Matrix3d r0;
  Eigen::Vector3d x0;
  Motion(0, 0, 0, &r0, &x0);
  double raw = 0, filtered = 0;
  int n = 0;
  for (int f = 0; f < 300; ++f) {
    const Eigen::Vector3d w(angle(rng), angle(rng), angle(rng));
    const Eigen::Matrix3d r = Eigen::AngleAxisd(w.norm(), w.normalized()) * r0;
    const Eigen::Vector3d x = x0 + Eigen::Vector3d(shift(rng), shift(rng), shift(rng));
    Eigen::Matrix3d out_r;
    Eigen::Vector3d out_x;
    filter.Filter(f / 30.0, r, x, &out_r, &out_x);
    if (f < 30) continue;
    raw += (x - x0).squaredNorm();
    filtered += (out_x - x0).squaredNorm();
    ++n;
  }
  EXPECT_LT(std::sqrt(filtered / n), 0.5 * std::sqrt(raw / n));  // measured 0.47
}

TEST(PoseFilter, AJumpIsFollowedAtOnce) {
  PoseFilter filter(PoseFilterParams{}, HandPoints(), 600);
  Eigen::Matrix3d r, out_r;
  Eigen::Vector3d x, out_x;
  Motion(0, 0, 0, &r, &x);
  for (int f = 0; f < 30; ++f) filter.Filter(f / 30.0, r, x, &out_r, &out_x);
  const Eigen::Matrix3d turned =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix() * r;
  const Eigen::Vector3d moved = x + Eigen::Vector3d(60, 0, 0);  // 80 px in the image
  filter.Filter(1.0, turned, moved, &out_r, &out_x);
  EXPECT_LT((out_x - moved).norm(), 1.0);
  EXPECT_LT(AngleDeg(out_r, turned), 0.2);
  EXPECT_GT(filter.last_discrepancy_px(), 50);
}

TEST(PoseFilter, ARepeatedTimeGivesTheLastPose) {
  PoseFilter filter(PoseFilterParams{}, HandPoints(), 600);
  Eigen::Matrix3d r, out_r;
  Eigen::Vector3d x, out_x;
  Motion(0, 0, 0, &r, &x);
  filter.Filter(0.5, r, x, &out_r, &out_x);
  filter.Filter(0.5, r, x + Eigen::Vector3d(30, 0, 0), &out_r, &out_x);
  EXPECT_LT((out_x - x).norm(), 1e-12);
}

}  // namespace
}  // namespace handar
