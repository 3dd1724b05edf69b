// Wavefront OBJ meshes (contacts --mesh F.obj, a surface file's `mesh:`, touch
// --surface-mesh): read by LoadMeshFile and flattened into the ray caster's triangles as
// the surface and contact loaders do.
#include "contacts/triangle_mesh.h"
#include "fuzz_target.h"
#include "render/obj_model.h"

HANDAR_FUZZ_TARGET(obj_mesh) {
  const std::string path = handar::fuzz::WriteScratchFile("mesh.obj", data);
  handar::fuzz::ExpectAcceptedOrInputError(
      [&] { handar::MeshFromGltf(handar::LoadMeshFile(path)); });
}
