#include "test_scenes.h"

#include <opencv2/imgproc.hpp>

#include "render/gltf_mesh.h"

namespace handar::testing {

GltfModel SquareModel(double size, const GltfMaterial& material, bool indexed) {
  GltfModel model;
  model.path = "square (built in code)";
  GltfPrimitive p;
  const float h = static_cast<float>(size / 2);
  // Counter-clockwise seen from -z (the camera side) after the OpenCV-to-GL flip.
  const glm::vec3 corners[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  const glm::vec2 uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const uint32_t order[6] = {0, 2, 1, 0, 3, 2};
  if (indexed) {
    p.positions.assign(corners, corners + 4);
    p.uv0.assign(uvs, uvs + 4);
    p.indices.assign(order, order + 6);
  } else {
    for (uint32_t i : order) {
      p.positions.push_back(corners[i]);
      p.uv0.push_back(uvs[i]);
    }
  }
  p.normals.assign(p.positions.size(), glm::vec3(0, 0, -1));
  p.material = 0;
  p.min = corners[0];
  p.max = corners[2];
  model.meshes.push_back({"square", {p}});
  model.materials.push_back(material);
  GltfNode node;
  node.name = "square";
  node.mesh = 0;
  model.nodes.push_back(node);
  model.roots = {0};
  return model;
}

void ComputeSquareTangents(GltfModel* model) { ComputeTangents(&model->meshes[0].primitives[0]); }

GltfMaterial EmissiveMaterial(const glm::vec3& rgb, AlphaMode mode, float alpha) {
  GltfMaterial m;
  m.base_color_factor = glm::vec4(0, 0, 0, alpha);
  m.metallic_factor = 0;
  m.roughness_factor = 1;
  m.emissive_factor = rgb;
  m.alpha_mode = mode;
  return m;
}

Offscreen::Offscreen(cv::Size size) {
  context = CreateOsmesaContext(size);
  renderer = std::make_unique<Renderer>(context.get());
  LightParams dark;
  dark.intensity = 0;
  dark.ambient = 0;
  renderer->SetLight(dark);
}

cv::Point2d DrawnCentroid(const cv::Mat& bgr, const cv::Vec3b& background, int threshold,
                          int* count) {
  double sx = 0, sy = 0;
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
      bool drawn = false;
      for (int k = 0; k < 3; ++k) drawn |= std::abs(c[k] - background[k]) > threshold;
      if (drawn) sx += x, sy += y, ++n;
    }
  if (count) *count = n;
  return n ? cv::Point2d(sx / n, sy / n) : cv::Point2d(-1, -1);
}

}  // namespace handar::testing
