// SolvePlanarPose (IPPE) against exact synthetic views of a plane, and against OpenCV's
// IPPE (cv::solvePnPGeneric) on noisy ones.
#include "vision/planar_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>
#include <vector>

namespace handar {
namespace {

struct View {
  std::vector<Eigen::Vector2d> object, image;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
};

// n points around a hand-sized ring on the plane z = 0 (as fingertips lie around the palm),
// seen from a random pose up to `max_tilt_deg` off the optical axis, either side of the
// plane toward the camera.
View RandomView(std::mt19937* rng, int n, double max_tilt_deg, double noise) {
  std::uniform_real_distribution<double> radius(35, 65), spread(-0.4, 0.4),
      tilt(-max_tilt_deg, max_tilt_deg), roll(-180, 180), offset(-80, 80), depth(250, 900);
  std::normal_distribution<double> jitter(0, noise);
  const double d2r = M_PI / 180;
  View view;
  Eigen::Matrix3d base = Eigen::Matrix3d::Identity();
  if ((*rng)() % 2) base = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  view.rotation = Eigen::AngleAxisd(roll(*rng) * d2r, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(tilt(*rng) * d2r, Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(tilt(*rng) * d2r, Eigen::Vector3d::UnitY()) * base;
  view.translation = {offset(*rng), offset(*rng), depth(*rng)};
  for (int i = 0; i < n; ++i) {
    const double angle = (i + spread(*rng)) * 2 * M_PI / n, r = radius(*rng);
    const Eigen::Vector2d q(r * std::cos(angle), r * std::sin(angle));
    const Eigen::Vector3d x = view.rotation.leftCols<2>() * q + view.translation;
    view.object.push_back(q);
    view.image.push_back(x.head<2>() / x.z() + (noise > 0
                                                    ? Eigen::Vector2d(jitter(*rng), jitter(*rng))
                                                    : Eigen::Vector2d::Zero()));
  }
  return view;
}

double AngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::Quaterniond(a).angularDistance(Eigen::Quaterniond(b)) * 180 / M_PI;
}

TEST(PlanarHomography, MapsExactCorrespondencesExactly) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const View view = RandomView(&rng, 4 + i % 5, 70, 0);
    const int n = static_cast<int>(view.object.size());
    Eigen::Matrix3d h;
    ASSERT_TRUE(PlanarHomography(view.object.data(), view.image.data(), n, &h)) << i;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d x = h * view.object[k].homogeneous();
      EXPECT_LT((x.head<2>() / x.z() - view.image[k]).norm(), 1e-10) << i << " " << k;
    }
  }
}

TEST(PlanarHomography, RefusesPointsThatDoNotFixIt) {
  std::vector<Eigen::Vector2d> line = {{0, 0}, {10, 0}, {20, 0}, {35, 0}};
  std::vector<Eigen::Vector2d> image = {{0, 0}, {0.1, 0}, {0.2, 0.01}, {0.3, 0.02}};
  Eigen::Matrix3d h;
  EXPECT_FALSE(PlanarHomography(line.data(), image.data(), 4, &h));  // collinear on the plane
  std::vector<Eigen::Vector2d> same(4, Eigen::Vector2d(5, 5));
  EXPECT_FALSE(PlanarHomography(same.data(), image.data(), 4, &h));  // one point four times
  EXPECT_FALSE(PlanarHomography(line.data(), image.data(), 3, &h));  // too few
  std::array<PlanarPose, 2> poses;
  EXPECT_EQ(SolvePlanarPose(line.data(), image.data(), 4, &poses), 0);
}

TEST(SolvePlanarPose, OneOfTheTwoIsTheExactPose) {
  std::mt19937 rng(2);
  for (int i = 0; i < 300; ++i) {
    const View view = RandomView(&rng, 4 + i % 3, 75, 0);
    std::array<PlanarPose, 2> poses;
    ASSERT_EQ(SolvePlanarPose(view.object.data(), view.image.data(),
                              static_cast<int>(view.object.size()), &poses),
              2)
        << i;
    // The true pose comes first (it reprojects exactly) ...
    EXPECT_LT(AngleDeg(poses[0].rotation, view.rotation), 1e-6) << i;
    EXPECT_LT((poses[0].translation - view.translation).norm(), 1e-6) << i;
    EXPECT_LT(poses[0].cost, 1e-16) << i;  // 1e-8 in normalised units: 6e-6 px at f = 600
    EXPECT_LE(poses[0].cost, poses[1].cost) << i;
    // ... and both are rotations.
    for (const PlanarPose& pose : poses) {
      EXPECT_LT((pose.rotation * pose.rotation.transpose() - Eigen::Matrix3d::Identity()).norm(),
                1e-9);
      EXPECT_NEAR(pose.rotation.determinant(), 1.0, 1e-9);
    }
  }
}

TEST(SolvePlanarPose, FindsOpenCVsTwoSolutionsOnNoisyPoints) {
  std::mt19937 rng(3);
  std::vector<double> first, second;
  for (int i = 0; i < 300; ++i) {
    const View view = RandomView(&rng, 4 + i % 3, 70, 1.0 / 600);  // a pixel at f = 600
    const int n = static_cast<int>(view.object.size());
    std::array<PlanarPose, 2> poses;
    ASSERT_EQ(SolvePlanarPose(view.object.data(), view.image.data(), n, &poses), 2) << i;
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (int k = 0; k < n; ++k) {
      object.emplace_back(view.object[k].x(), view.object[k].y(), 0);
      image.emplace_back(view.image[k].x(), view.image[k].y());
    }
    std::vector<cv::Mat> rvecs, tvecs;
    ASSERT_EQ(cv::solvePnPGeneric(object, image, cv::Matx33d::eye(), cv::noArray(), rvecs, tvecs,
                                  false, cv::SOLVEPNP_IPPE),
              2);
    for (int s = 0; s < 2; ++s) {
      cv::Matx33d r;
      cv::Rodrigues(rvecs[s], r);
      Eigen::Matrix3d rotation;
      cv::cv2eigen(r, rotation);
      // Each of OpenCV's solutions is one of ours (the order can differ on near ties).
      const double angle =
          std::min(AngleDeg(rotation, poses[0].rotation), AngleDeg(rotation, poses[1].rotation));
      (s == 0 ? first : second).push_back(angle);
    }
  }
  std::sort(first.begin(), first.end());
  std::sort(second.begin(), second.end());
  // Both solve from a homography of the same points, by different linear methods: they
  // agree to within the noise.
  EXPECT_LT(first[first.size() / 2], 0.01);
  EXPECT_LT(first.back(), 0.5);
  EXPECT_LT(second[second.size() / 2], 0.01);
  EXPECT_LT(second.back(), 0.5);
  std::printf("  OpenCV's first solution: median %.4f, max %.4f deg; second: %.4f, %.4f deg\n",
              first[first.size() / 2], first.back(), second[second.size() / 2], second.back());
}

}  // namespace
}  // namespace handar
