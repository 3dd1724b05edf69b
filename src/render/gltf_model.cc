#include "render/gltf_model.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <glm/gtc/type_ptr.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <utility>

#include "core/errors.h"
#include "render/gltf_accessor.h"
#include "render/gltf_mesh.h"

namespace handar {
namespace {

constexpr size_t kMaxJoints = 64;  // the size of the joint array in shaders/pbr.vert

// Collects unsupported features once each, in the order first seen.
class Unsupported {
 public:
  void Add(const std::string& feature) {
    if (seen_.insert(feature).second) list_.push_back(feature);
  }
  std::vector<std::string> Take() { return std::move(list_); }

 private:
  std::set<std::string> seen_;
  std::vector<std::string> list_;
};

TextureSlot Slot(int index, int uv_set, Unsupported* unsupported) {
  if (uv_set != 0 && index >= 0)
    unsupported->Add("texCoord " + std::to_string(uv_set) + " (TEXCOORD_0 is used)");
  return {index, 0};
}

GltfMaterial ConvertMaterial(const tinygltf::Material& m, Unsupported* unsupported) {
  GltfMaterial out;
  out.name = m.name;
  const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() == 4)
    out.base_color_factor = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                      pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
  out.base_color = Slot(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, unsupported);
  out.metallic_factor = static_cast<float>(pbr.metallicFactor);
  out.roughness_factor = static_cast<float>(pbr.roughnessFactor);
  out.metallic_roughness =
      Slot(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, unsupported);
  out.normal = Slot(m.normalTexture.index, m.normalTexture.texCoord, unsupported);
  out.normal_scale = static_cast<float>(m.normalTexture.scale);
  out.occlusion = Slot(m.occlusionTexture.index, m.occlusionTexture.texCoord, unsupported);
  out.occlusion_strength = static_cast<float>(m.occlusionTexture.strength);
  out.emissive = Slot(m.emissiveTexture.index, m.emissiveTexture.texCoord, unsupported);
  if (m.emissiveFactor.size() == 3)
    out.emissive_factor = glm::vec3(m.emissiveFactor[0], m.emissiveFactor[1], m.emissiveFactor[2]);
  out.alpha_mode = m.alphaMode == "MASK"    ? AlphaMode::kMask
                   : m.alphaMode == "BLEND" ? AlphaMode::kBlend
                                            : AlphaMode::kOpaque;
  out.alpha_cutoff = static_cast<float>(m.alphaCutoff);
  out.double_sided = m.doubleSided;
  for (const auto& [name, value] : m.extensions) unsupported->Add("material extension " + name);
  return out;
}

// Texture images for tinygltf, decoded by OpenCV, RGBA8 as tinygltf's own loader gives.
// tinygltf hands an image in a buffer view to the loader without checking that the view lies
// inside its buffer (libFuzzer with AddressSanitizer: stb_image, and OpenCV after it, read
// past a 1268-byte buffer), so the view is checked here first; `model` is the one loading.
bool DecodeImage(tinygltf::Image* image, const int, std::string* error, std::string*, int, int,
                 const unsigned char* bytes, int size, void* model) {
  const auto fail = [&](const std::string& what) {
    if (error) *error += what + "\n";
    return false;
  };
  std::string problem;
  if (image->bufferView >= 0 &&
      !CheckedBufferView(*static_cast<const tinygltf::Model*>(model), image->bufferView, &problem))
    return fail("an image " + problem);
  cv::Mat decoded;
  try {
    if (size > 0)
      decoded = cv::imdecode(cv::Mat(1, size, CV_8U, const_cast<unsigned char*>(bytes)),
                             cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  const int channels = decoded.channels();
  if (decoded.empty() || (channels != 1 && channels != 3 && channels != 4))
    return fail("an image cannot be decoded");
  if (decoded.depth() != CV_8U)
    decoded.convertTo(decoded, CV_8U, decoded.depth() == CV_16U ? 1.0 / 257 : 1.0);
  cv::Mat rgba;
  cv::cvtColor(decoded, rgba,
               channels == 1   ? cv::COLOR_GRAY2RGBA
               : channels == 3 ? cv::COLOR_BGR2RGBA
                               : cv::COLOR_BGRA2RGBA);
  image->width = rgba.cols;
  image->height = rgba.rows;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image.assign(rgba.data, rgba.data + rgba.total() * rgba.elemSize());
  return true;
}

// Pixels of image `index` as RGBA8, or an InputError naming the image's file.
cv::Mat ImagePixels(const tinygltf::Model& model, int index, const GltfAccessorReader& reader) {
  if (index < 0 || index >= static_cast<int>(model.images.size()))
    reader.Fail("a texture refers to missing image " + std::to_string(index));
  const tinygltf::Image& image = model.images[static_cast<size_t>(index)];
  const std::string name = image.uri.empty() ? "image " + std::to_string(index) : image.uri;
  if (image.image.empty() || image.width <= 0 || image.height <= 0)
    reader.Fail("texture image " + name + " is missing or cannot be decoded");
  const int channels = image.component;
  const int depth = image.bits == 16 ? CV_16U : CV_8U;
  if (channels < 1 || channels > 4 || (image.bits != 8 && image.bits != 16) ||
      image.image.size() <
          static_cast<size_t>(image.width) * image.height * channels * (image.bits / 8))
    reader.Fail("texture image " + name + " has an unsupported pixel format");
  const cv::Mat wrapped(image.height, image.width, CV_MAKETYPE(depth, channels),
                        const_cast<unsigned char*>(image.image.data()));
  cv::Mat eight = wrapped;
  if (depth == CV_16U) wrapped.convertTo(eight, CV_MAKETYPE(CV_8U, channels), 1.0 / 257);
  cv::Mat rgba;
  if (channels == 4) rgba = eight.clone();
  if (channels == 3) cv::cvtColor(eight, rgba, cv::COLOR_RGB2RGBA);
  if (channels == 1) cv::cvtColor(eight, rgba, cv::COLOR_GRAY2RGBA);
  if (channels == 2) {  // grey + alpha
    std::vector<cv::Mat> planes;
    cv::split(eight, planes);
    cv::merge(std::vector<cv::Mat>{planes[0], planes[0], planes[0], planes[1]}, rgba);
  }
  return rgba;
}

GltfNode ConvertNode(const tinygltf::Node& n) {
  GltfNode out;
  out.name = n.name;
  out.mesh = n.mesh;
  out.skin = n.skin;
  if (n.matrix.size() == 16) {
    glm::dmat4 m = glm::make_mat4(n.matrix.data());
    // A TRS decomposition without shear (the spec forbids shear in node matrices).
    for (int c = 0; c < 3; ++c) out.scale[c] = static_cast<float>(glm::length(glm::dvec3(m[c])));
    glm::dmat3 rotation{glm::dvec3(m[0]) / static_cast<double>(out.scale.x),
                        glm::dvec3(m[1]) / static_cast<double>(out.scale.y),
                        glm::dvec3(m[2]) / static_cast<double>(out.scale.z)};
    if (glm::determinant(rotation) < 0) {
      out.scale.x = -out.scale.x;
      rotation[0] = -rotation[0];
    }
    out.rotation = glm::quat(glm::quat_cast(rotation));
    out.translation = glm::vec3(m[3]);
  }
  if (n.translation.size() == 3)
    out.translation = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
  if (n.rotation.size() == 4)  // glTF stores x, y, z, w; glm::quat takes w first
    out.rotation = glm::quat(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                             static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2]));
  if (n.scale.size() == 3) out.scale = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
  return out;
}

void ConvertHierarchy(const tinygltf::Model& model, const GltfAccessorReader& reader,
                      GltfModel* out) {
  for (const tinygltf::Node& n : model.nodes) out->nodes.push_back(ConvertNode(n));
  const int count = static_cast<int>(out->nodes.size());
  for (int i = 0; i < count; ++i) {
    for (int child : model.nodes[static_cast<size_t>(i)].children) {
      if (child < 0 || child >= count || child == i ||
          out->nodes[static_cast<size_t>(child)].parent >= 0)
        reader.Fail("node " + std::to_string(i) + " has an invalid child " + std::to_string(child));
      out->nodes[static_cast<size_t>(child)].parent = i;
      out->nodes[static_cast<size_t>(i)].children.push_back(child);
    }
    const GltfNode& node = out->nodes[static_cast<size_t>(i)];
    if (node.mesh >= static_cast<int>(model.meshes.size()) ||
        node.skin >= static_cast<int>(model.skins.size()))
      reader.Fail("node " + std::to_string(i) + " refers to a missing mesh or skin");
  }
  // A cycle leaves some node without a path to a parentless one.
  for (int i = 0; i < count; ++i) {
    int steps = 0;
    for (int n = i; n >= 0; n = out->nodes[static_cast<size_t>(n)].parent)
      if (++steps > count) reader.Fail("the node hierarchy has a cycle");
  }
  const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (scene < static_cast<int>(model.scenes.size())) {
    for (int root : model.scenes[static_cast<size_t>(scene)].nodes) {
      if (root < 0 || root >= count) reader.Fail("the scene refers to a missing node");
      out->roots.push_back(root);
    }
  } else {
    for (int i = 0; i < count; ++i)
      if (out->nodes[static_cast<size_t>(i)].parent < 0) out->roots.push_back(i);
  }
}

void ConvertSkins(const tinygltf::Model& model, const GltfAccessorReader& reader, GltfModel* out) {
  for (const tinygltf::Skin& s : model.skins) {
    GltfSkin skin;
    skin.name = s.name;
    for (int joint : s.joints) {
      if (joint < 0 || joint >= static_cast<int>(out->nodes.size()))
        reader.Fail("skin " + s.name + " refers to a missing joint node");
      skin.joints.push_back(joint);
    }
    if (skin.joints.size() > kMaxJoints)
      reader.Fail("skin " + s.name + " has " + std::to_string(skin.joints.size()) +
                  " joints; at most " + std::to_string(kMaxJoints) + " are supported");
    skin.inverse_bind.assign(skin.joints.size(), glm::mat4(1.0f));
    if (s.inverseBindMatrices >= 0) {
      const std::vector<float> m = reader.Floats(s.inverseBindMatrices, 16, "inverseBindMatrices");
      if (m.size() != 16 * skin.joints.size())
        reader.Fail("skin " + s.name + " has a wrong number of inverse bind matrices");
      for (size_t j = 0; j < skin.joints.size(); ++j)
        skin.inverse_bind[j] = glm::make_mat4(m.data() + 16 * j);
    }
    out->skins.push_back(std::move(skin));
  }
}

void ConvertAnimations(const tinygltf::Model& model, const GltfAccessorReader& reader,
                       Unsupported* unsupported, GltfModel* out) {
  for (const tinygltf::Animation& a : model.animations) {
    GltfAnimation animation;
    animation.name = a.name;
    for (const tinygltf::AnimationChannel& c : a.channels) {
      if (c.target_path == "weights") {
        unsupported->Add("morph target weight animation");
        continue;
      }
      if (c.sampler < 0 || c.sampler >= static_cast<int>(a.samplers.size()) || c.target_node < 0 ||
          c.target_node >= static_cast<int>(out->nodes.size()))
        reader.Fail("animation " + a.name + " has an invalid channel");
      const tinygltf::AnimationSampler& s = a.samplers[static_cast<size_t>(c.sampler)];
      GltfAnimationChannel channel;
      channel.node = c.target_node;
      channel.path = c.target_path == "rotation" ? AnimationPath::kRotation
                     : c.target_path == "scale"  ? AnimationPath::kScale
                                                 : AnimationPath::kTranslation;
      channel.interpolation = s.interpolation == "STEP"          ? Interpolation::kStep
                              : s.interpolation == "CUBICSPLINE" ? Interpolation::kCubicSpline
                                                                 : Interpolation::kLinear;
      channel.times = reader.Floats(s.input, 1, "animation input");
      const int components = channel.path == AnimationPath::kRotation ? 4 : 3;
      const std::vector<float> v = reader.Floats(s.output, components, "animation output");
      const size_t per_key = channel.interpolation == Interpolation::kCubicSpline ? 3 : 1;
      if (channel.times.empty() || v.size() != channel.times.size() * per_key * components ||
          !std::is_sorted(channel.times.begin(), channel.times.end()))
        reader.Fail("animation " + a.name + " has inconsistent keys");
      for (size_t k = 0; k < v.size() / components; ++k)
        channel.values.emplace_back(v[k * components], v[k * components + 1], v[k * components + 2],
                                    components == 4 ? v[k * 4 + 3] : 0.0f);
      animation.duration = std::max(animation.duration, channel.times.back());
      animation.channels.push_back(std::move(channel));
    }
    out->animations.push_back(std::move(animation));
  }
}

bool IsBinaryGltf(const std::string& path, const GltfAccessorReader& reader) {
  // A directory opens as a stream whose size tinygltf reads as ~2^63 bytes (std::bad_alloc);
  // a FIFO or device would block.
  std::error_code ignored;  // a name too long to look up is refused by the open below
  const std::filesystem::file_status status = std::filesystem::status(path, ignored);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    reader.Fail("not a regular file");
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  if (!in) reader.Fail("cannot read the file");
  in.read(magic, 4);
  return in.gcount() == 4 && std::string(magic, 4) == "glTF";
}

}  // namespace

GltfModel SingleMeshModel(GltfPrimitive primitive, GltfMaterial material, const std::string& name) {
  GltfModel model;
  if (material.name.empty()) material.name = name;
  model.materials.push_back(std::move(material));
  primitive.material = 0;
  model.meshes.push_back({name, {std::move(primitive)}});
  GltfNode node;
  node.name = name;
  node.mesh = 0;
  model.nodes.push_back(std::move(node));
  model.roots.push_back(0);
  return model;
}

int GltfModel::FindNode(const std::string& name) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

GltfModel LoadGltf(const std::string& path) {
  tinygltf::Model model;
  const GltfAccessorReader reader(model, path);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(DecodeImage, &model);
  std::string error, warning;
  const bool binary = IsBinaryGltf(path, reader);
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &error, &warning, path)
                         : loader.LoadASCIIFromFile(&model, &error, &warning, path);
  if (!ok) {
    while (!error.empty() && error.back() == '\n') error.pop_back();
    reader.Fail(std::string("not a valid glTF ") + (binary ? "binary" : "file") +
                (error.empty() ? "" : ": " + error));
  }
  GltfModel out;
  out.path = path;
  Unsupported unsupported;
  for (const std::string& e : model.extensionsUsed) unsupported.Add("extension " + e);
  if (!model.cameras.empty()) unsupported.Add("cameras (the calibrated camera is used)");
  ConvertHierarchy(model, reader, &out);
  for (const tinygltf::Texture& t : model.textures) {
    GltfTexture texture;
    texture.name = t.name;
    texture.rgba = ImagePixels(model, t.source, reader);
    if (t.sampler >= static_cast<int>(model.samplers.size())) reader.Fail("missing sampler");
    if (t.sampler >= 0) {
      const tinygltf::Sampler& s = model.samplers[static_cast<size_t>(t.sampler)];
      texture.wrap_s = s.wrapS;
      texture.wrap_t = s.wrapT;
      if (s.magFilter > 0) texture.mag_filter = s.magFilter;
      if (s.minFilter > 0) texture.min_filter = s.minFilter;
    }
    out.textures.push_back(std::move(texture));
  }
  for (const tinygltf::Material& m : model.materials)
    out.materials.push_back(ConvertMaterial(m, &unsupported));
  for (const GltfMaterial& m : out.materials)
    for (const TextureSlot* slot :
         {&m.base_color, &m.metallic_roughness, &m.normal, &m.occlusion, &m.emissive})
      if (slot->texture >= static_cast<int>(out.textures.size()))
        reader.Fail("material " + m.name + " refers to a missing texture");
  for (const tinygltf::Mesh& m : model.meshes)
    out.meshes.push_back(
        ConvertMesh(m, reader, out.materials, [&](const std::string& f) { unsupported.Add(f); }));
  ConvertSkins(model, reader, &out);
  ConvertAnimations(model, reader, &unsupported, &out);
  out.unsupported = unsupported.Take();
  return out;
}

}  // namespace handar
