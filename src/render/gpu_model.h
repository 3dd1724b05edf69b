// The GL copy of a GltfModel: one vertex array per primitive and its textures,
// uploaded once (sRGB or linear by use: base colour and emissive are sRGB, spec
// 3.9.2), and the binding of a metallic-roughness material to shaders/pbr.frag.
#pragma once

#include <memory>
#include <vector>

#include "render/contact_shadow.h"
#include "render/gl_mesh.h"
#include "render/gl_texture.h"
#include "render/gltf_model.h"
#include "render/model_pose.h"
#include "render/shader_program.h"

namespace handar {

// 1x1 textures standing in for empty material slots.
struct DefaultTextures {
  DefaultTextures();
  GlTexture white;  // multiplies by one
};

class GpuModel {
 public:
  explicit GpuModel(const GltfModel& model);

  const GltfModel& model() const { return model_; }
  const GlMesh& mesh(int mesh, int primitive) const {
    return *meshes_[static_cast<size_t>(mesh)][static_cast<size_t>(primitive)];
  }
  // Nodes reachable from the scene's roots, parents first.
  const std::vector<int>& drawn_nodes() const { return drawn_nodes_; }

  // Sets the material uniforms of `material` (-1: the default material) and binds its
  // textures to units 0-4; the normal map applies only to meshes with tangents.
  void BindMaterial(int material, bool has_tangents, const DefaultTextures& defaults,
                    ShaderProgram* program) const;

  struct ContactShadow {
    ContactShadowImage image;
    GlTexture texture;
  };
  // The model's contact shadow, made in `pose` and uploaded on first use, then kept (a
  // re-posed model keeps the shadow of its first pose).
  const ContactShadow& contact_shadow(const ModelPose& pose) const;

 private:
  const GlTexture& Texture(const TextureSlot& slot, bool srgb, const DefaultTextures& d) const;

  const GltfModel& model_;
  std::vector<std::vector<std::unique_ptr<GlMesh>>> meshes_;
  std::vector<int> drawn_nodes_;
  mutable std::vector<std::unique_ptr<GlTexture>> linear_, srgb_;  // uploaded on first use
  mutable std::unique_ptr<ContactShadow> shadow_;                    // made on first use
};

}  // namespace handar
