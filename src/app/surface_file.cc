#include "app/surface_file.h"

#include "contacts/triangle_mesh.h"
#include "render/obj_model.h"

namespace handar {

SurfaceMesh LoadSurfaceMesh(const std::string& path) {
  const TriangleMesh triangles = MeshFromGltf(LoadMeshFile(path));
  SurfaceMesh mesh;
  mesh.vertices.reserve(triangles.vertices().size());
  for (const Eigen::Vector3f& v : triangles.vertices())
    mesh.vertices.emplace_back(v.x(), v.y(), v.z());
  mesh.triangles.reserve(triangles.triangles().size());
  for (const Eigen::Vector3i& t : triangles.triangles())
    mesh.triangles.emplace_back(t[0], t[1], t[2]);
  return mesh;
}

SurfaceMapping LoadSurface(const std::string& path, const std::string& mesh_path) {
  SurfaceMapping mapping = ReadSurfaceMapping(path);
  if (!mesh_path.empty()) mapping.mesh_file = mesh_path;
  if (!mapping.mesh_file.empty()) mapping.mesh = LoadSurfaceMesh(mapping.mesh_file);
  return mapping;
}

}  // namespace handar
