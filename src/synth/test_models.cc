#include "synth/test_models.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "synth/teapot.h"

namespace handar {
namespace {

constexpr int kRepeat = 10497, kLinear = 9729, kClamp = 33071;
// Mipmapped, nearest level: on llvmpipe a trilinear fetch costs about twice as much,
// and the teapot's fragments are most of a frame (1.3 ms of ~9 at 640x480).
constexpr int kLinearMipmapNearest = 9985;

int AddTexture(const cv::Mat& rgba, const std::string& name, GltfModel* model, int wrap = kRepeat) {
  GltfTexture texture;
  texture.rgba = rgba;
  texture.name = name;
  texture.wrap_s = texture.wrap_t = wrap;
  texture.mag_filter = kLinear;
  texture.min_filter = kLinearMipmapNearest;
  model->textures.push_back(texture);
  return static_cast<int>(model->textures.size()) - 1;
}

int AddNode(const std::string& name, int mesh, const glm::vec3& translation,
            const glm::quat& rotation, GltfModel* model) {
  GltfNode node;
  node.name = name;
  node.mesh = mesh;
  node.translation = translation;
  node.rotation = rotation;
  model->nodes.push_back(node);
  const int index = static_cast<int>(model->nodes.size()) - 1;
  model->roots.push_back(index);
  return index;
}

// Blue-and-white glaze with gold bands: cell (i, j) of an 8x8 checker; every fourth row
// gold. Returns base colour and metallic-roughness (G roughness, B metallic) images.
void GlazeTextures(cv::Mat* base, cv::Mat* metallic_roughness, cv::Mat* normal) {
  const int size = 256, cell = size / 8;
  *base = cv::Mat(size, size, CV_8UC4);
  *metallic_roughness = cv::Mat(size, size, CV_8UC4);
  cv::Mat height(size, size, CV_32F);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const int i = y / cell, j = x / cell;
      const bool gold = i % 4 == 3, blue = (i + j) % 2 == 0;
      base->at<cv::Vec4b>(y, x) = gold   ? cv::Vec4b(212, 175, 55, 255)
                                  : blue ? cv::Vec4b(30, 60, 160, 255)
                                         : cv::Vec4b(235, 228, 210, 255);
      metallic_roughness->at<cv::Vec4b>(y, x) =
          cv::Vec4b(255, gold ? 80 : (blue ? 60 : 150), gold ? 255 : 0, 255);
      // A dimple at each cell centre, for the normal map.
      const double dx = (x % cell) - cell / 2.0 + 0.5, dy = (y % cell) - cell / 2.0 + 0.5;
      height.at<float>(y, x) = static_cast<float>(std::exp(-(dx * dx + dy * dy) / 40.0));
    }
  *normal = cv::Mat(size, size, CV_8UC4);
  const auto h = [&](int y, int x) {
    return height.at<float>((y + size) % size, (x + size) % size);
  };
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      // Central differences (the texture repeats); tangent space is +x right, +y
      // image-up, so the image-down gradient changes sign.
      const float gx = 2.0f * (h(y, x + 1) - h(y, x - 1)), gy = 2.0f * (h(y + 1, x) - h(y - 1, x));
      const glm::vec3 n = glm::normalize(glm::vec3(-gx, gy, 1.0f));
      normal->at<cv::Vec4b>(y, x) =
          cv::Vec4b(static_cast<uchar>(std::lround(127.5f * (n.x + 1))),
                    static_cast<uchar>(std::lround(127.5f * (n.y + 1))),
                    static_cast<uchar>(std::lround(127.5f * (n.z + 1))), 255);
    }
}

// A quad of `width` x `height` in its node's x-y plane facing +z, optional vertex colours.
GltfPrimitive Quad(float width, float height, int material, bool coloured) {
  GltfPrimitive p;
  const float w = width / 2, h = height / 2;
  p.positions = {{-w, -h, 0}, {w, -h, 0}, {w, h, 0}, {-w, h, 0}};
  p.normals.assign(4, glm::vec3(0, 0, 1));
  p.uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // v = 0 at the top edge (glTF image rows)
  if (coloured)
    p.colors = {{1, 0.2f, 0.2f, 1}, {0.2f, 1, 0.2f, 1}, {0.2f, 0.2f, 1, 1}, {1, 1, 1, 1}};
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = material;
  p.min = p.positions[0];
  p.max = p.positions[2];
  return p;
}

}  // namespace

GltfModel MakeTeapotModel(int segments) {
  GltfModel model;
  model.path = "teapot (generated)";
  cv::Mat base, metallic_roughness, normal;
  GlazeTextures(&base, &metallic_roughness, &normal);
  GltfMaterial glaze;
  glaze.name = "glaze";
  glaze.base_color.texture = AddTexture(base, "glaze base colour", &model);
  glaze.metallic_roughness.texture =
      AddTexture(metallic_roughness, "glaze metallic-roughness", &model);
  glaze.normal.texture = AddTexture(normal, "glaze dimples", &model);
  model.materials.push_back(glaze);
  GltfPrimitive teapot = TessellateTeapot(segments, 1.0 / 30);
  teapot.material = 0;
  model.meshes.push_back({"teapot", {teapot}});
  AddNode("teapot", 0, glm::vec3(0), glm::quat(1, 0, 0, 0), &model);
  return model;
}

GltfModel MakePanelsModel() {
  GltfModel model;
  model.path = "panels (generated)";
  // Lattice: alpha 0 in round holes, 1 elsewhere.
  cv::Mat lattice(128, 128, CV_8UC4, cv::Scalar(255, 255, 255, 255));
  for (int y = 16; y < 128; y += 32)
    for (int x = 16; x < 128; x += 32)
      cv::circle(lattice, {x, y}, 11, cv::Scalar(255, 255, 255, 0), -1);
  const int lattice_texture = AddTexture(lattice, "lattice", &model, kClamp);

  const auto material = [&](const std::string& name, glm::vec4 colour, AlphaMode mode,
                            bool two_sided) {
    GltfMaterial m;
    m.name = name;
    m.base_color_factor = colour;
    m.metallic_factor = 0;
    m.roughness_factor = 0.6f;
    m.alpha_mode = mode;
    m.double_sided = two_sided;
    model.materials.push_back(m);
    return static_cast<int>(model.materials.size()) - 1;
  };
  const int plate = material("vertex colours", {1, 1, 1, 1}, AlphaMode::kOpaque, false);
  const int mask = material("lattice mask", {1, 0.55f, 0.1f, 1}, AlphaMode::kMask, false);
  model.materials[static_cast<size_t>(mask)].base_color.texture = lattice_texture;
  const int red_glass = material("red glass", {1, 0.15f, 0.1f, 0.5f}, AlphaMode::kBlend, true);
  const int blue_glass = material("blue glass", {0.1f, 0.3f, 1, 0.5f}, AlphaMode::kBlend, true);
  const int card = material("double-sided card", {0.2f, 0.8f, 0.3f, 1}, AlphaMode::kOpaque, true);

  const glm::quat none(1, 0, 0, 0);
  const glm::quat turned = glm::angleAxis(static_cast<float>(M_PI), glm::vec3(0, 1, 0));
  const auto add = [&](const std::string& name, GltfPrimitive p, glm::vec3 at, glm::quat r) {
    model.meshes.push_back({name, {std::move(p)}});
    AddNode(name, static_cast<int>(model.meshes.size()) - 1, at, r, &model);
  };
  add("plate", Quad(0.16f, 0.12f, plate, true), {-0.03f, 0, 0}, none);
  add("lattice", Quad(0.08f, 0.08f, mask, false), {-0.05f, 0.01f, 0.02f}, none);
  add("blue glass", Quad(0.07f, 0.07f, blue_glass, false), {0.0f, -0.015f, 0.05f}, none);
  add("red glass", Quad(0.07f, 0.07f, red_glass, false), {0.025f, 0.01f, 0.03f}, none);
  // Seen from its back: drawn only because the material is double-sided.
  add("card", Quad(0.04f, 0.1f, card, false), {0.08f, 0, 0.01f}, turned);
  return model;
}

}  // namespace handar
