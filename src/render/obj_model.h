// Wavefront OBJ meshes (geometry only: `v` and `f` records; polygons as fans, 1-based or
// negative indices, v/vt/vn forms) as a one-node GltfModel with a plain grey material,
// so the renderer and the ray caster take them like glTF. Normals are computed.
#pragma once

#include <string>

#include "render/gltf_model.h"

namespace handar {

// InputError naming the file and line for a missing file, a malformed record, an index
// out of range or a file without faces.
GltfModel LoadObj(const std::string& path);

// A mesh file by its extension: .obj (any case) through LoadObj, anything else (.gltf,
// .glb) through LoadGltf; the loaders' InputErrors name the file.
GltfModel LoadMeshFile(const std::string& path);

}  // namespace handar
