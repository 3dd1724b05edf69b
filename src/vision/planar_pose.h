// The two poses of a plane seen in one image, from four to a few points on it (IPPE,
// infinitesimal plane-based pose estimation: Collins and Bartoli, IJCV 2014), with
// fixed-size Eigen types and no allocation.
//
// A homography H maps the plane's (x, y) to normalised image coordinates. At the points'
// centroid q0 (seen at v = H(q0)) the plane's pose R fixes the Jacobian J of that map:
// J = [I | -v] R[:, 0:2] / depth. Writing R = Rv R', where Rv turns the optical axis onto
// the ray through v, gives J = B R'[0:2, 0:2] / depth with B = [I | -v] Rv[:, 0:2]; the
// 2x2 block of a rotation has the largest singular value 1, so the block is A / gamma for
// A = B^-1 J and gamma its largest singular value. The block fixes the rotation's first two
// columns up to the sign of their third components: the two solutions, a plane and its
// mirror about the line of sight. Each translation is then the linear least-squares one
// for its rotation. Noise-free points give the true pose exactly as one of the two.
#pragma once

#include <Eigen/Core>
#include <array>

namespace handar {

inline constexpr int kMaxPlanarPoints = 8;

struct PlanarPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // plane (z = 0) → camera
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double cost = 0;  // sum of squared reprojection errors, normalised image units
};

// `object`: n points on the plane z = 0 (their x, y); `image`: where they are seen, in
// normalised (undistorted, K removed) coordinates; 4 <= n <= kMaxPlanarPoints, no three of
// the object points on a line. Fills both solutions, the one with the lower reprojection
// cost first, and returns 2; returns 0 when the points give no homography (degenerate).
int SolvePlanarPose(const Eigen::Vector2d* object, const Eigen::Vector2d* image, int n,
                    std::array<PlanarPose, 2>* poses);

// The homography (up to scale) that maps object to image points by the normalised DLT;
// false when degenerate. Exposed for its tests.
bool PlanarHomography(const Eigen::Vector2d* object, const Eigen::Vector2d* image, int n,
                      Eigen::Matrix3d* homography);

}  // namespace handar
