// The object's surface as one triangle soup in object coordinates (mm), with a bounding
// volume hierarchy for ray casts: each contact's viewing ray is intersected with it
// (002, "we project the contact points from the image coordinates back to the 3D scene,
// where the rays projected from the camera intersect with the surface of the object 3D
// model"). Intersection is Moller-Trumbore (1997), both faces of each triangle.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "render/gltf_model.h"

namespace handar {

struct RayHit {
  double distance = 0;  // along the (unit) ray direction
  int triangle = -1;    // index into TriangleMesh::triangles
  Eigen::Vector3d point;
  Eigen::Vector3d normal;  // unit geometric normal, facing the ray's origin
};

class TriangleMesh {
 public:
  TriangleMesh() = default;
  TriangleMesh(std::vector<Eigen::Vector3f> vertices, std::vector<Eigen::Vector3i> triangles);

  // Nearest intersection of origin + s * direction (direction unit, s > 0); false when
  // the ray misses every triangle.
  bool Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                 RayHit* hit) const;

  const std::vector<Eigen::Vector3f>& vertices() const { return vertices_; }
  const std::vector<Eigen::Vector3i>& triangles() const { return triangles_; }
  // Unit normal of triangle `t` from its winding (counter-clockwise = front).
  Eigen::Vector3d FaceNormal(int t) const;
  double TriangleArea(int t) const;
  // Centre and radius of a sphere holding every vertex (the bounding box's).
  Eigen::Vector3d BoundsCenter() const { return (box_min_ + box_max_) / 2; }
  double BoundsRadius() const { return (box_max_ - box_min_).norm() / 2; }

 private:
  struct Node {
    Eigen::Vector3f min, max;
    int first = 0, count = 0;   // leaf: triangles order_[first, first + count)
    int left = -1, right = -1;  // inner node: children
  };
  int Build(int first, int count);
  bool IntersectTriangle(int t, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                         double* distance) const;

  std::vector<Eigen::Vector3f> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<int> order_;  // triangle indices, grouped by leaf
  std::vector<Eigen::Vector3f> centroid_;
  std::vector<Node> nodes_;
  Eigen::Vector3d box_min_{0, 0, 0}, box_max_{0, 0, 0};
};

// Every triangle of the model's default scene, placed by its node transforms (the rest
// pose), in model units. InputError naming the file when it holds no triangle or a
// non-finite position.
TriangleMesh MeshFromGltf(const GltfModel& model);

}  // namespace handar
