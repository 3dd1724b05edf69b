#include "render/contact_shadow.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace handar {
namespace {

struct Footprint {
  std::array<glm::vec3, 3> v;  // model units, after the node's transform
  float low;                   // its lowest y
};

}  // namespace

ContactShadowImage MakeContactShadow(const GltfModel& model, const ModelPose& pose, int size) {
  std::vector<Footprint> triangles;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    const GltfNode& node = model.nodes[n];
    if (node.mesh < 0) continue;
    const glm::mat4& to_model = pose.NodeTransform(static_cast<int>(n));
    for (const GltfPrimitive& p : model.meshes[static_cast<size_t>(node.mesh)].primitives) {
      const size_t count = p.indices.empty() ? p.positions.size() : p.indices.size();
      for (size_t i = 0; i + 2 < count; i += 3) {
        Footprint t;
        for (size_t k = 0; k < 3; ++k) {
          const size_t index = p.indices.empty() ? i + k : p.indices[i + k];
          if (index >= p.positions.size()) continue;
          t.v[k] = glm::vec3(to_model * glm::vec4(p.positions[index], 1.0f));
          lo = glm::min(lo, t.v[k]), hi = glm::max(hi, t.v[k]);
        }
        t.low = std::min({t.v[0].y, t.v[1].y, t.v[2].y});
        triangles.push_back(t);
      }
    }
  }
  ContactShadowImage out;
  if (triangles.empty()) return out;
  const float height = std::max(hi.y - lo.y, 1e-6f);
  // 0.3 of the footprint's larger side around it: room for the blur's fall-off (the quad
  // is drawn blended, so each bit of it costs).
  const float side = std::max({hi.x - lo.x, hi.z - lo.z, 1e-6f});
  const float pad = 0.3f * side;
  const float cx = 0.5f * (lo.x + hi.x), cz = 0.5f * (lo.z + hi.z), half = 0.5f * side + pad;
  out.x0 = cx - half, out.x1 = cx + half, out.z0 = cz - half, out.z1 = cz + half;
  out.base_y = lo.y;
  const float scale = static_cast<float>(size) / (2 * half);
  // Highest first, so the parts nearest the plane are painted last and set the density:
  // a part half the model's height up casts half as dark a shadow.
  std::sort(triangles.begin(), triangles.end(),
            [](const Footprint& a, const Footprint& b) { return a.low > b.low; });
  cv::Mat density = cv::Mat::zeros(size, size, CV_32F);
  for (const Footprint& t : triangles) {
    cv::Point corners[3];
    for (size_t k = 0; k < 3; ++k)
      corners[k] = cv::Point(static_cast<int>(std::lround((t.v[k].x - out.x0) * scale * 16)),
                             static_cast<int>(std::lround((t.v[k].z - out.z0) * scale * 16)));
    const double weight = std::exp(-1.4 * (t.low - lo.y) / height);
    cv::fillConvexPoly(density, corners, 3, cv::Scalar(weight), cv::LINE_8, 4);
  }
  // Soft: sigma a tenth of the model's side.
  cv::GaussianBlur(density, density, cv::Size(), 0.1 * side * scale);
  cv::Mat alpha;
  density.convertTo(alpha, CV_8U, 255);
  const cv::Mat black = cv::Mat::zeros(size, size, CV_8U);
  const cv::Mat planes[] = {black, black, black, alpha};
  cv::merge(planes, 4, out.rgba);
  return out;
}

}  // namespace handar
