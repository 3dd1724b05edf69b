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
                     const std::vector<GltfMaterial>& materials, const ReportUnsupported& report);

// Smooth vertex normals: the sum of the (area-weighted) normals of adjacent triangles.
void ComputeNormals(GltfPrimitive* primitive);

// Vertex tangents from the texture coordinates (Lengyel 2001: per-triangle dP/du,
// summed, orthogonalised against the normal). w is the sign that makes
// cross(normal, tangent) * w point toward decreasing v, glTF's +Y of normal maps.
void ComputeTangents(GltfPrimitive* primitive);

}  // namespace handar
