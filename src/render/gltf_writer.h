// Writes a GltfModel (gltf_model.h) as a binary glTF 2.0 file (.glb): nodes, meshes,
// metallic-roughness materials, textures embedded as PNG with their samplers, and
// skins. Animations are not written. Used to author the bundled test models; the
// loader reads back what it writes (tests/render/gltf_model_test.cc).
#pragma once

#include <string>

#include "render/gltf_model.h"

namespace handar {

// Writes `model` to `path` through a temporary file renamed into place; RuntimeFailure
// when the file cannot be written.
void SaveGlb(const GltfModel& model, const std::string& path);

}  // namespace handar
