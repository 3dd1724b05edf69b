// glTF mesh primitives (spec 3.7.2) into triangle lists with the attributes the
// renderer draws; strips and fans become lists, missing normals are computed. Internal
// to gltf_model.cc.
#pragma once

#include <functional>
#include <string>

#include "render/gltf_accessor.h"
#include "render/gltf_model.h"

namespace handar {

using ReportUnsupported = std::function<void(const std::string& feature)>;

GltfMesh ConvertMesh(const tinygltf::Mesh& mesh, const GltfAccessorReader& reader,
                     size_t material_count, const ReportUnsupported& report);

// Smooth vertex normals: the sum of the (area-weighted) normals of adjacent triangles.
void ComputeNormals(GltfPrimitive* primitive);

}  // namespace handar
