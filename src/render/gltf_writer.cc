#include "render/gltf_writer.h"

#include <tiny_gltf.h>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/errors.h"

namespace handar {
namespace {

class GlbBuilder {
 public:
  GlbBuilder() { model_.buffers.emplace_back(); }

  // Appends `bytes` as a buffer view (4-byte aligned) and returns its index.
  int View(const void* data, size_t bytes, int target) {
    std::vector<unsigned char>& buffer = model_.buffers[0].data;
    while (buffer.size() % 4) buffer.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), p, p + bytes);
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size()) - 1;
  }

  template <typename T>
  int Accessor(const std::vector<T>& values, int component_type, int type, int target) {
    if (values.empty()) return -1;
    tinygltf::Accessor accessor;
    accessor.bufferView = View(values.data(), values.size() * sizeof(T), target);
    accessor.componentType = component_type;
    accessor.type = type;
    accessor.count =
        values.size() /
        static_cast<size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(type)));
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  tinygltf::Model& model() { return model_; }

 private:
  tinygltf::Model model_;
};

constexpr int kArray = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

tinygltf::TextureInfo Info(const TextureSlot& slot) {
  tinygltf::TextureInfo info;
  info.index = slot.texture;
  return info;
}

void AddMaterial(const GltfMaterial& m, tinygltf::Model* out) {
  tinygltf::Material material;
  material.name = m.name;
  const glm::vec4& c = m.base_color_factor;
  material.pbrMetallicRoughness.baseColorFactor = {c.r, c.g, c.b, c.a};
  material.pbrMetallicRoughness.baseColorTexture = Info(m.base_color);
  material.pbrMetallicRoughness.metallicFactor = m.metallic_factor;
  material.pbrMetallicRoughness.roughnessFactor = m.roughness_factor;
  material.pbrMetallicRoughness.metallicRoughnessTexture = Info(m.metallic_roughness);
  material.normalTexture.index = m.normal.texture;
  material.normalTexture.scale = m.normal_scale;
  material.occlusionTexture.index = m.occlusion.texture;
  material.occlusionTexture.strength = m.occlusion_strength;
  material.emissiveTexture = Info(m.emissive);
  material.emissiveFactor = {m.emissive_factor.r, m.emissive_factor.g, m.emissive_factor.b};
  material.alphaMode = m.alpha_mode == AlphaMode::kMask    ? "MASK"
                       : m.alpha_mode == AlphaMode::kBlend ? "BLEND"
                                                           : "OPAQUE";
  material.alphaCutoff = m.alpha_cutoff;
  material.doubleSided = m.double_sided;
  out->materials.push_back(material);
}

void AddTexture(const GltfTexture& t, GlbBuilder* builder) {
  cv::Mat bgra;
  cv::cvtColor(t.rgba, bgra, cv::COLOR_RGBA2BGRA);
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", bgra, png)) throw RuntimeFailure("gltf: cannot encode a texture");
  tinygltf::Model& model = builder->model();
  tinygltf::Image image;
  image.name = t.name;
  image.mimeType = "image/png";
  image.bufferView = builder->View(png.data(), png.size(), 0);
  model.images.push_back(image);
  tinygltf::Sampler sampler;
  sampler.wrapS = t.wrap_s;
  sampler.wrapT = t.wrap_t;
  sampler.magFilter = t.mag_filter;
  sampler.minFilter = t.min_filter;
  model.samplers.push_back(sampler);
  tinygltf::Texture texture;
  texture.name = t.name;
  texture.source = static_cast<int>(model.images.size()) - 1;
  texture.sampler = static_cast<int>(model.samplers.size()) - 1;
  model.textures.push_back(texture);
}

tinygltf::Primitive AddPrimitive(const GltfPrimitive& p, GlbBuilder* builder) {
  tinygltf::Primitive out;
  out.mode = TINYGLTF_MODE_TRIANGLES;
  out.material = p.material;
  std::vector<float> flat;
  for (const glm::vec3& v : p.positions) flat.insert(flat.end(), {v.x, v.y, v.z});
  const int position = builder->Accessor(flat, kFloat, TINYGLTF_TYPE_VEC3, kArray);
  builder->model().accessors[static_cast<size_t>(position)].minValues = {p.min.x, p.min.y, p.min.z};
  builder->model().accessors[static_cast<size_t>(position)].maxValues = {p.max.x, p.max.y, p.max.z};
  out.attributes["POSITION"] = position;
  const auto add = [&](const char* name, const auto& values, int components, int type) {
    std::vector<float> data;
    for (const auto& v : values)
      for (int c = 0; c < components; ++c) data.push_back(v[c]);
    if (!data.empty()) out.attributes[name] = builder->Accessor(data, kFloat, type, kArray);
  };
  add("NORMAL", p.normals, 3, TINYGLTF_TYPE_VEC3);
  add("TEXCOORD_0", p.uv0, 2, TINYGLTF_TYPE_VEC2);
  add("COLOR_0", p.colors, 4, TINYGLTF_TYPE_VEC4);
  add("TANGENT", p.tangents, 4, TINYGLTF_TYPE_VEC4);
  add("WEIGHTS_0", p.weights, 4, TINYGLTF_TYPE_VEC4);
  std::vector<uint16_t> joints;
  for (const glm::u16vec4& j : p.joints) joints.insert(joints.end(), {j.x, j.y, j.z, j.w});
  if (!joints.empty())
    out.attributes["JOINTS_0"] = builder->Accessor(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                                   TINYGLTF_TYPE_VEC4, kArray);
  out.indices = builder->Accessor(p.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                  TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  return out;
}

void AddNodes(const GltfModel& model, GlbBuilder* builder) {
  tinygltf::Model& out = builder->model();
  for (const GltfNode& n : model.nodes) {
    tinygltf::Node node;
    node.name = n.name;
    node.mesh = n.mesh;
    node.skin = n.skin;
    node.children = n.children;
    node.translation = {n.translation.x, n.translation.y, n.translation.z};
    node.rotation = {n.rotation.x, n.rotation.y, n.rotation.z, n.rotation.w};
    node.scale = {n.scale.x, n.scale.y, n.scale.z};
    out.nodes.push_back(node);
  }
  for (const GltfSkin& s : model.skins) {
    tinygltf::Skin skin;
    skin.name = s.name;
    skin.joints = s.joints;
    std::vector<float> matrices;
    for (const glm::mat4& m : s.inverse_bind)
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) matrices.push_back(m[c][r]);
    skin.inverseBindMatrices = builder->Accessor(matrices, kFloat, TINYGLTF_TYPE_MAT4, 0);
    out.skins.push_back(skin);
  }
  tinygltf::Scene scene;
  scene.nodes = model.roots;
  out.scenes.push_back(scene);
  out.defaultScene = 0;
}

}  // namespace

void SaveGlb(const GltfModel& model, const std::string& path) {
  GlbBuilder builder;
  tinygltf::Model& out = builder.model();
  out.asset.version = "2.0";
  out.asset.generator = "handar";
  for (const GltfTexture& t : model.textures) AddTexture(t, &builder);
  for (const GltfMaterial& m : model.materials) AddMaterial(m, &out);
  for (const GltfMesh& m : model.meshes) {
    tinygltf::Mesh mesh;
    mesh.name = m.name;
    for (const GltfPrimitive& p : m.primitives)
      mesh.primitives.push_back(AddPrimitive(p, &builder));
    out.meshes.push_back(mesh);
  }
  AddNodes(model, &builder);
  std::ostringstream glb;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&out, glb, false, true))
    throw RuntimeFailure("gltf: cannot serialise " + path);
  const std::string temporary = path + ".tmp";
  {
    std::ofstream file(temporary, std::ios::binary);
    file << glb.str();
    if (!file) throw RuntimeFailure("gltf: cannot write " + temporary);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw RuntimeFailure("gltf: cannot rename " + temporary + " to " + path);
}

}  // namespace handar
