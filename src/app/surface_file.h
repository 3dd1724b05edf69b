// The located surface as the app loads it: the surface file (thermal/surface_mapper.h) and,
// when it names one, the surface's triangle mesh, read with the renderer's mesh loaders
// (OBJ or glTF, render/obj_model.h) and flattened by the contact mapper's
// MeshFromGltf (contacts/triangle_mesh.h). Mesh coordinates are surface millimetres: x
// right, y down along the surface, z into it; a widget layout's (x, y) are the mesh's x and
// y (the layout seen along z), so a touch presses the widget under its hit point's (x, y).
#pragma once

#include <string>

#include "thermal/surface_mapper.h"

namespace handar {

// Every triangle of the file's default scene; InputError naming the file when it is
// missing, malformed or holds no triangle.
SurfaceMesh LoadSurfaceMesh(const std::string& path);

// ReadSurfaceMapping, then the mesh it names; `mesh_path`, when given, replaces it.
SurfaceMapping LoadSurface(const std::string& path, const std::string& mesh_path = "");

}  // namespace handar
