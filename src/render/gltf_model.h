// A glTF 2.0 asset (.gltf or .glb) read with tinygltf into plain CPU-side arrays: node
// hierarchy, meshes, metallic-roughness materials, textures with their samplers, skins
// and animations (Khronos glTF 2.0 specification, sections 3.5-3.11). No GL here; the
// GPU copy is made by the renderer. Features the renderer does not draw are listed by
// name in `unsupported`, once each, so the caller can report them.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handar {

enum class AlphaMode { kOpaque, kMask, kBlend };

struct GltfTexture {
  cv::Mat rgba;  // CV_8UC4, top row first as in the file
  // Sampler, as glTF (GL) enums; defaults per the spec: repeat, linear, mipmapped.
  int wrap_s = 10497, wrap_t = 10497;
  int mag_filter = 9729, min_filter = 9987;
  std::string name;
};

// Texture reference of a material slot; texture -1 when the slot is empty.
struct TextureSlot {
  int texture = -1;
  int uv_set = 0;
};

struct GltfMaterial {
  std::string name;
  glm::vec4 base_color_factor{1.0f};
  TextureSlot base_color;
  float metallic_factor = 1.0f, roughness_factor = 1.0f;
  TextureSlot metallic_roughness;  // roughness in G, metallic in B
  TextureSlot normal;
  float normal_scale = 1.0f;
  TextureSlot occlusion;  // R
  float occlusion_strength = 1.0f;
  TextureSlot emissive;
  glm::vec3 emissive_factor{0.0f};
  AlphaMode alpha_mode = AlphaMode::kOpaque;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
};

// One triangle list; attributes other than positions may be empty.
struct GltfPrimitive {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uv0;
  std::vector<glm::vec4> colors;  // COLOR_0, RGB expanded with alpha 1
  // TANGENT (xyz, w = bitangent sign), computed from the UVs when a normal-mapped
  // material needs it and the file has none.
  std::vector<glm::vec4> tangents;
  std::vector<glm::u16vec4> joints;
  std::vector<glm::vec4> weights;
  std::vector<uint32_t> indices;  // empty: non-indexed, vertices taken in order
  int material = -1;              // -1: the spec's default material
  glm::vec3 min{0.0f}, max{0.0f};
};

struct GltfMesh {
  std::string name;
  std::vector<GltfPrimitive> primitives;
};

struct GltfNode {
  std::string name;
  int parent = -1;
  std::vector<int> children;
  int mesh = -1, skin = -1;
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
};

struct GltfSkin {
  std::string name;
  std::vector<int> joints;  // node indices
  std::vector<glm::mat4> inverse_bind;
};

enum class AnimationPath { kTranslation, kRotation, kScale };
enum class Interpolation { kLinear, kStep, kCubicSpline };

struct GltfAnimationChannel {
  int node = -1;
  AnimationPath path = AnimationPath::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<float> times;
  // One value per key (xyz or quaternion xyzw); cubic splines store in-tangent, value,
  // out-tangent per key as the spec does.
  std::vector<glm::vec4> values;
};

struct GltfAnimation {
  std::string name;
  std::vector<GltfAnimationChannel> channels;
  float duration = 0.0f;
};

struct GltfModel {
  std::string path;
  std::vector<GltfNode> nodes;
  std::vector<int> roots;  // nodes of the default scene
  std::vector<GltfMesh> meshes;
  std::vector<GltfMaterial> materials;
  std::vector<GltfTexture> textures;
  std::vector<GltfSkin> skins;
  std::vector<GltfAnimation> animations;
  // Features present in the file that the renderer does not draw, one entry each.
  std::vector<std::string> unsupported;

  // Node index of `name`, or -1.
  int FindNode(const std::string& name) const;
};

// A model of one node drawing one primitive with one material (meshes made in code or
// read from formats without a scene graph); `name` names the node and mesh, and the
// material when it has no name of its own.
GltfModel SingleMeshModel(GltfPrimitive primitive, GltfMaterial material, const std::string& name);

// Loads `path` (.gltf with its files, or .glb). A missing, malformed or inconsistent
// file, or a texture file that cannot be read, is an InputError naming the file.
GltfModel LoadGltf(const std::string& path);

}  // namespace handar
