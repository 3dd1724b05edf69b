#include "synth/scene_models.h"

#include <cmath>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace handar {
namespace {

constexpr int kClamp = 33071, kNearest = 9728, kLinearMipmapLinear = 9987;

void Bounds(GltfPrimitive* p) {
  p->min = p->max = p->positions.front();
  for (const glm::vec3& v : p->positions) {
    p->min = glm::min(p->min, v);
    p->max = glm::max(p->max, v);
  }
}

void AddRootMesh(const std::string& name, GltfPrimitive primitive, GltfModel* model) {
  Bounds(&primitive);
  model->meshes.push_back({name, {std::move(primitive)}});
  GltfNode node;
  node.name = name;
  node.mesh = static_cast<int>(model->meshes.size()) - 1;
  model->nodes.push_back(node);
  model->roots.push_back(static_cast<int>(model->nodes.size()) - 1);
}

}  // namespace

GltfModel MakeForearmModel(const cv::Point3d& wrist_mm) {
  GltfModel model;
  model.path = "forearm (generated)";
  GltfMaterial skin;
  skin.name = "skin";
  skin.metallic_factor = 0;
  skin.roughness_factor = 0.55f;
  model.materials.push_back(skin);

  // Semi-axes across (x) and through (z) the arm, at the wrist and at the far end.
  constexpr int kSegments = 32;
  // Long enough to leave the frame at every distance drawn, as a real arm does: a hand
  // wholly inside the frame with its arm would look like a floating limb.
  constexpr double kStart = 12, kLength = 650;  // mm: from inside the wrist, past the elbow
  constexpr double kAx0 = 22, kAz0 = 15, kAx1 = 29, kAz1 = 21;
  GltfPrimitive p;
  p.material = 0;
  for (int ring = 0; ring < 2; ++ring) {
    const double ax = ring == 0 ? kAx0 : kAx1, az = ring == 0 ? kAz0 : kAz1;
    const double y = wrist_mm.y + (ring == 0 ? kStart : -kLength);
    for (int s = 0; s < kSegments; ++s) {
      const double a = 2 * M_PI * s / kSegments;
      const double cx = std::cos(a), sz = std::sin(a);
      p.positions.emplace_back(wrist_mm.x + ax * cx, y, wrist_mm.z + az * sz);
      p.normals.push_back(glm::normalize(glm::vec3(cx / ax, 0, sz / az)));
    }
  }
  for (int s = 0; s < kSegments; ++s) {
    const uint32_t a = s, b = (s + 1) % kSegments, c = a + kSegments, d = b + kSegments;
    p.indices.insert(p.indices.end(), {a, b, c, b, d, c});  // counter-clockwise from outside
  }
  // The far end's cap.
  const uint32_t centre = static_cast<uint32_t>(p.positions.size());
  p.positions.emplace_back(wrist_mm.x, wrist_mm.y - kLength, wrist_mm.z);
  p.normals.emplace_back(0, -1, 0);
  for (int s = 0; s < kSegments; ++s) {
    const uint32_t first = static_cast<uint32_t>(p.positions.size());
    p.positions.push_back(p.positions[static_cast<size_t>(kSegments) + s]);
    p.normals.emplace_back(0, -1, 0);
    if (s > 0) p.indices.insert(p.indices.end(), {centre, first - 1, first});
  }
  p.indices.insert(p.indices.end(),
                   {centre, static_cast<uint32_t>(p.positions.size() - 1), centre + 1});
  AddRootMesh("forearm", std::move(p), &model);
  return model;
}

cv::Point3d MarkerCentreInHand(double size_mm) {
  // Beside the little finger's side of the palm (hand-frame +x for a left hand), level
  // with the knuckles, on a card 25 mm behind the palm's mid-plane.
  return {70 + 0.75 * size_mm, 20, -25};
}

GltfModel MakeMarkerModel(int id, double size_mm) {
  GltfModel model;
  model.path = "ArUco marker (generated)";
  constexpr int kCodePx = 240, kMarginPx = kCodePx / 4;
  cv::Mat code;
  cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), id, kCodePx,
                        code, 1);
  cv::Mat card(kCodePx + 2 * kMarginPx, kCodePx + 2 * kMarginPx, CV_8UC1, cv::Scalar(255));
  code.copyTo(card(cv::Rect(kMarginPx, kMarginPx, kCodePx, kCodePx)));
  GltfTexture texture;
  cv::cvtColor(card, texture.rgba, cv::COLOR_GRAY2RGBA);
  texture.name = "aruco";
  texture.wrap_s = texture.wrap_t = kClamp;
  texture.mag_filter = kNearest;
  texture.min_filter = kLinearMipmapLinear;
  model.textures.push_back(texture);
  GltfMaterial paper;
  paper.name = "paper";
  paper.metallic_factor = 0;
  paper.roughness_factor = 0.9f;
  paper.base_color_factor = glm::vec4(0.85f, 0.85f, 0.85f, 1.0f);
  paper.base_color.texture = 0;
  model.materials.push_back(paper);

  const cv::Point3d c = MarkerCentreInHand(size_mm);
  const float h = static_cast<float>(size_mm * 0.75);  // half the card: code + margin
  const glm::vec3 o(c.x, c.y, c.z);
  GltfPrimitive p;
  p.positions = {o + glm::vec3(-h, -h, 0), o + glm::vec3(h, -h, 0), o + glm::vec3(h, h, 0),
                 o + glm::vec3(-h, h, 0)};
  p.normals.assign(4, glm::vec3(0, 0, 1));
  p.uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // image row 0 at the card's +y edge
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = 0;
  AddRootMesh("marker", std::move(p), &model);
  return model;
}

}  // namespace handar
