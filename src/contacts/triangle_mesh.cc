#include "contacts/triangle_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "render/model_pose.h"

namespace handar {
namespace {

constexpr int kLeafSize = 4;

// Slab test of a ray against a box; true when it enters before `limit`.
bool HitsBox(const Eigen::Vector3f& min, const Eigen::Vector3f& max, const Eigen::Vector3d& origin,
             const Eigen::Vector3d& inverse_direction, double limit) {
  double near = 0, far = limit;
  for (int a = 0; a < 3; ++a) {
    double t0 = (min[a] - origin[a]) * inverse_direction[a];
    double t1 = (max[a] - origin[a]) * inverse_direction[a];
    if (t0 > t1) std::swap(t0, t1);
    near = std::max(near, t0);
    far = std::min(far, t1);
    if (near > far) return false;
  }
  return true;
}

}  // namespace

TriangleMesh::TriangleMesh(std::vector<Eigen::Vector3f> vertices,
                           std::vector<Eigen::Vector3i> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  if (vertices_.empty()) return;
  Eigen::Vector3f lo = vertices_[0], hi = vertices_[0];
  for (const Eigen::Vector3f& v : vertices_) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  box_min_ = lo.cast<double>();
  box_max_ = hi.cast<double>();
  order_.resize(triangles_.size());
  centroid_.resize(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) {
    order_[t] = static_cast<int>(t);
    const Eigen::Vector3i& i = triangles_[t];
    centroid_[t] = (vertices_[i[0]] + vertices_[i[1]] + vertices_[i[2]]) / 3.0f;
  }
  nodes_.reserve(2 * triangles_.size() / kLeafSize + 2);
  if (!triangles_.empty()) Build(0, static_cast<int>(triangles_.size()));
}

// Median split along the box's longest axis: O(n log n), good enough for meshes of a
// few hundred thousand triangles.
int TriangleMesh::Build(int first, int count) {
  Node node;
  node.min = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  node.max = -node.min;
  for (int k = first; k < first + count; ++k)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3f& v = vertices_[triangles_[order_[k]][c]];
      node.min = node.min.cwiseMin(v);
      node.max = node.max.cwiseMax(v);
    }
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (node.max - node.min).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half,
                   order_.begin() + first + count,
                   [&](int a, int b) { return centroid_[a][axis] < centroid_[b][axis]; });
  const int left = Build(first, half);
  const int right = Build(first + half, count - half);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

bool TriangleMesh::IntersectTriangle(int t, const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& direction, double* distance) const {
  const Eigen::Vector3i& i = triangles_[t];
  const Eigen::Vector3d v0 = vertices_[i[0]].cast<double>();
  const Eigen::Vector3d e1 = vertices_[i[1]].cast<double>() - v0;
  const Eigen::Vector3d e2 = vertices_[i[2]].cast<double>() - v0;
  const Eigen::Vector3d p = direction.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-12) return false;  // parallel to the triangle's plane
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = origin - v0;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = direction.dot(q) * inv;
  if (v < 0 || u + v > 1) return false;
  const double d = e2.dot(q) * inv;
  if (d <= 1e-9) return false;
  *distance = d;
  return true;
}

bool TriangleMesh::Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             RayHit* hit) const {
  if (nodes_.empty()) return false;
  const Eigen::Vector3d inverse = direction.cwiseInverse();
  double best = std::numeric_limits<double>::infinity();
  int best_triangle = -1;
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!HitsBox(node.min, node.max, origin, inverse, best)) continue;
    if (node.left < 0) {
      for (int k = node.first; k < node.first + node.count; ++k) {
        double d;
        if (IntersectTriangle(order_[k], origin, direction, &d) && d < best) {
          best = d;
          best_triangle = order_[k];
        }
      }
    } else if (top + 2 <= 64) {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  if (best_triangle < 0) return false;
  hit->distance = best;
  hit->triangle = best_triangle;
  hit->point = origin + best * direction;
  hit->normal = FaceNormal(best_triangle);
  if (hit->normal.dot(direction) > 0) hit->normal = -hit->normal;
  return true;
}

Eigen::Vector3d TriangleMesh::FaceNormal(int t) const {
  const Eigen::Vector3i& i = triangles_[t];
  const Eigen::Vector3d v0 = vertices_[i[0]].cast<double>();
  const Eigen::Vector3d n =
      (vertices_[i[1]].cast<double>() - v0).cross(vertices_[i[2]].cast<double>() - v0);
  const double length = n.norm();
  return length > 0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d(0, 0, 1);
}

double TriangleMesh::TriangleArea(int t) const {
  const Eigen::Vector3i& i = triangles_[t];
  const Eigen::Vector3d v0 = vertices_[i[0]].cast<double>();
  return 0.5 *
         (vertices_[i[1]].cast<double>() - v0).cross(vertices_[i[2]].cast<double>() - v0).norm();
}

TriangleMesh MeshFromGltf(const GltfModel& model) {
  const ModelPose pose(model);
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> stack(model.roots.begin(), model.roots.end());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const GltfNode& node = model.nodes[static_cast<size_t>(n)];
    for (int child : node.children) stack.push_back(child);
    if (node.mesh < 0) continue;
    const glm::mat4& m = pose.NodeTransform(n);
    for (const GltfPrimitive& primitive : model.meshes[static_cast<size_t>(node.mesh)].primitives) {
      const int base = static_cast<int>(vertices.size());
      for (const glm::vec3& p : primitive.positions) {
        const glm::vec4 q = m * glm::vec4(p, 1.0f);
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
          throw InputError(model.path + ": mesh has a non-finite vertex position");
        vertices.emplace_back(q.x, q.y, q.z);
      }
      const int count = static_cast<int>(primitive.indices.empty() ? primitive.positions.size()
                                                                   : primitive.indices.size());
      for (int k = 0; k + 2 < count; k += 3) {
        Eigen::Vector3i t;
        for (int c = 0; c < 3; ++c)
          t[c] = base + static_cast<int>(primitive.indices.empty()
                                             ? k + c
                                             : primitive.indices[static_cast<size_t>(k) + c]);
        triangles.push_back(t);
      }
    }
  }
  if (triangles.empty()) throw InputError(model.path + ": mesh has no triangles");
  return TriangleMesh(std::move(vertices), std::move(triangles));
}

}  // namespace handar
