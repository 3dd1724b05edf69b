// Starting poses of a planar point set for the pose refinement, without allocation: the
// homography from the plane to the normalised image (DLT on Hartley-normalised points,
// the null vector of the 9x9 normal matrix), decomposed into a rotation and translation,
// and its mirror: a plane seen under perspective from a distance is nearly as well
// explained with its normal reflected about the line of sight (the two-fold ambiguity that
// IPPE reports as its two solutions). Both are meant as starts for Levenberg-Marquardt,
// which moves each into its own minimum.
#pragma once

#include <Eigen/Core>
#include <array>

namespace handar {

// `plane`: n >= 4 points (x, y) on the plane z = 0 of the object frame, not all on one
// line; `image`: their normalised image coordinates. Fills up to two (rotation,
// translation) pairs mapping the object frame to the camera and returns how many (0 when
// the points are degenerate or the plane is not in front of the camera).
int PlanarPoseStarts(const Eigen::Vector2d* plane, const Eigen::Vector2d* image, int n,
                     std::array<Eigen::Matrix3d, 2>* rotations,
                     std::array<Eigen::Vector3d, 2>* translations);

}  // namespace handar
