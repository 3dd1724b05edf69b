// glTF 2.0 models a user passes with --model: .glb when the bytes start with the binary
// magic, else .gltf (JSON; external buffers and images resolve in the scratch folder).
#include <algorithm>

#include "fuzz_target.h"
#include "render/gltf_model.h"

HANDAR_FUZZ_TARGET(gltf) {
  const bool binary = data.size() >= 4 && std::equal(data.begin(), data.begin() + 4, "glTF");
  const std::string path =
      handar::fuzz::WriteScratchFile(binary ? "model.glb" : "model.gltf", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] { handar::LoadGltf(path); });
}
