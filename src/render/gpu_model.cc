#include "render/gpu_model.h"

namespace handar {
namespace {

std::unique_ptr<GlMesh> UploadPrimitive(const GltfPrimitive& p) {
  auto mesh = std::make_unique<GlMesh>();
  const auto floats = [](const auto& v) { return reinterpret_cast<const float*>(v.data()); };
  mesh->SetFloats(kPositionAttribute, 3, floats(p.positions), p.positions.size());
  mesh->SetFloats(kNormalAttribute, 3, floats(p.normals), p.normals.size());
  if (!p.uv0.empty()) mesh->SetFloats(kUv0Attribute, 2, floats(p.uv0), p.uv0.size());
  if (!p.colors.empty()) mesh->SetFloats(kColorAttribute, 4, floats(p.colors), p.colors.size());
  if (!p.tangents.empty())
    mesh->SetFloats(kTangentAttribute, 4, floats(p.tangents), p.tangents.size());
  if (!p.joints.empty()) {
    mesh->SetUshorts(kJointsAttribute, 4, reinterpret_cast<const uint16_t*>(p.joints.data()),
                     p.joints.size());
    mesh->SetFloats(kWeightsAttribute, 4, floats(p.weights), p.weights.size());
  }
  if (!p.indices.empty()) mesh->SetIndices(p.indices);
  return mesh;
}

}  // namespace

DefaultTextures::DefaultTextures() {
  white.Upload(cv::Mat(1, 1, CV_8UC4, cv::Scalar::all(255)), TextureParams{});
}

GpuModel::GpuModel(const GltfModel& model) : model_(model) {
  for (const GltfMesh& mesh : model.meshes) {
    meshes_.emplace_back();
    for (const GltfPrimitive& p : mesh.primitives) meshes_.back().push_back(UploadPrimitive(p));
  }
  std::vector<int> stack(model.roots.rbegin(), model.roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    drawn_nodes_.push_back(n);
    const std::vector<int>& children = model.nodes[static_cast<size_t>(n)].children;
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
  linear_.resize(model.textures.size());
  srgb_.resize(model.textures.size());
}

const GlTexture& GpuModel::Texture(const TextureSlot& slot, bool srgb,
                                   const DefaultTextures& defaults) const {
  if (slot.texture < 0) return defaults.white;
  std::unique_ptr<GlTexture>& texture = (srgb ? srgb_ : linear_)[static_cast<size_t>(slot.texture)];
  if (!texture) {
    const GltfTexture& t = model_.textures[static_cast<size_t>(slot.texture)];
    TextureParams params;
    params.wrap_s = t.wrap_s;
    params.wrap_t = t.wrap_t;
    params.mag_filter = t.mag_filter;
    params.min_filter = t.min_filter;
    params.srgb = srgb;
    texture = std::make_unique<GlTexture>();
    texture->Upload(t.rgba, params);
  }
  return *texture;
}

void GpuModel::BindMaterial(int index, bool has_tangents, const DefaultTextures& defaults,
                            ShaderProgram* program) const {
  static const GltfMaterial kDefault;  // spec 3.9.6: white, metallic 1, roughness 1
  const GltfMaterial& m = index < 0 ? kDefault : model_.materials[static_cast<size_t>(index)];
  program->Set("u_base_color_factor", m.base_color_factor);
  program->Set("u_metallic_factor", m.metallic_factor);
  program->Set("u_roughness_factor", m.roughness_factor);
  program->Set("u_emissive_factor", m.emissive_factor);
  program->Set("u_normal_scale", m.normal_scale);
  program->Set("u_occlusion_strength", m.occlusion.texture >= 0 ? m.occlusion_strength : 0.0f);
  program->Set("u_has_normal_texture", m.normal.texture >= 0 && has_tangents ? 1 : 0);
  program->Set("u_has_base_color_texture", m.base_color.texture >= 0 ? 1 : 0);
  program->Set("u_has_metallic_roughness_texture", m.metallic_roughness.texture >= 0 ? 1 : 0);
  program->Set("u_has_occlusion_texture", m.occlusion.texture >= 0 ? 1 : 0);
  program->Set("u_has_emissive_texture", m.emissive.texture >= 0 ? 1 : 0);
  program->Set("u_alpha_mode", static_cast<int>(m.alpha_mode));
  program->Set("u_alpha_cutoff", m.alpha_cutoff);
  const std::pair<const char*, const GlTexture*> units[] = {
      {"u_base_color_texture", &Texture(m.base_color, true, defaults)},
      {"u_metallic_roughness_texture", &Texture(m.metallic_roughness, false, defaults)},
      {"u_normal_texture", &Texture(m.normal, false, defaults)},
      {"u_occlusion_texture", &Texture(m.occlusion, false, defaults)},
      {"u_emissive_texture", &Texture(m.emissive, true, defaults)}};
  for (int unit = 0; unit < 5; ++unit) {
    units[unit].second->Bind(unit);
    program->Set(units[unit].first, unit);
  }
}

const GpuModel::ContactShadow& GpuModel::contact_shadow(const ModelPose& pose) const {
  if (!shadow_) {
    shadow_ = std::make_unique<ContactShadow>();
    shadow_->image = MakeContactShadow(model_, pose);
    if (!shadow_->image.rgba.empty()) shadow_->texture.Upload(shadow_->image.rgba, TextureParams{});
  }
  return *shadow_;
}

}  // namespace handar
