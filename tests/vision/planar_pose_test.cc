// PlanarPoseStarts on exact projections of planar point sets: the homography's pose is the
// true one, the second start is its mirror about the line of sight, degenerate input
// gives nothing.
#include "vision/planar_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace handar {
namespace {

constexpr int kN = 6;
const std::array<Eigen::Vector2d, kN> kPlane = {Eigen::Vector2d(-80, 40), Eigen::Vector2d(-25, 120),
                                                Eigen::Vector2d(15, 130), Eigen::Vector2d(60, 108),
                                                Eigen::Vector2d(85, 72),  Eigen::Vector2d(0, 0)};

void Project(const Eigen::Matrix3d& r, const Eigen::Vector3d& t,
             std::array<Eigen::Vector2d, kN>* image) {
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector3d x = r * Eigen::Vector3d(kPlane[i].x(), kPlane[i].y(), 0) + t;
    (*image)[i] = x.head<2>() / x.z();
  }
}

TEST(PlanarPoseStarts, TheFirstStartIsTheTruePose) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> axis(-1, 1), tilt(-0.8, 0.8), offset(-80, 80);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d w(axis(rng), axis(rng), axis(rng));
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(tilt(rng), w.normalized()) *
                               Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::Vector3d t(offset(rng), offset(rng), 300 + 2 * i);
    std::array<Eigen::Vector2d, kN> image;
    Project(r, t, &image);
    std::array<Eigen::Matrix3d, 2> rotations;
    std::array<Eigen::Vector3d, 2> translations;
    const int n =
        PlanarPoseStarts(kPlane.data(), image.data(), 4 + i % 3, &rotations, &translations);
    ASSERT_GE(n, 1) << i;
    EXPECT_LT(Eigen::Quaterniond(rotations[0]).angularDistance(Eigen::Quaterniond(r)), 1e-6) << i;
    EXPECT_LT((translations[0] - t).norm(), 1e-5 * t.norm()) << i;
    if (n == 2) {
      // The mirror's normal is the true one reflected about the line of sight.
      const Eigen::Vector3d sight = t.normalized(), normal = r.col(2);
      const Eigen::Vector3d mirrored = 2 * normal.dot(sight) * sight - normal;
      EXPECT_LT((rotations[1].col(2) - mirrored).norm(), 1e-6) << i;
      EXPECT_LT((translations[1] - t).norm(), 1e-5 * t.norm()) << i;
    }
  }
}

TEST(PlanarPoseStarts, PointsOnALineOrTooFewGiveNothing) {
  std::array<Eigen::Vector2d, kN> line, image;
  for (int i = 0; i < kN; ++i) line[i] = {10.0 * i, 5.0 * i};
  std::array<Eigen::Matrix3d, 2> rotations;
  std::array<Eigen::Vector3d, 2> translations;
  Project(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 400), &image);
  EXPECT_EQ(PlanarPoseStarts(kPlane.data(), image.data(), 3, &rotations, &translations), 0);
  for (int i = 0; i < kN; ++i) image[i] = line[i] / 400.0;
  EXPECT_EQ(PlanarPoseStarts(line.data(), image.data(), kN, &rotations, &translations), 0);
}

}  // namespace
}  // namespace handar
