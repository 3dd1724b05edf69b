#include "render/obj_model.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.h"
#include "render/gltf_mesh.h"

namespace handar {

GltfModel LoadObj(const std::string& path) {
  std::error_code ignored;  // a name too long to look up is no such file, not an exception
  if (!std::filesystem::is_regular_file(path, ignored))
    throw InputError(path + ": no such mesh file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the mesh file");
  GltfPrimitive primitive;
  std::string line;
  int number = 0;
  const auto fail = [&](const std::string& what) {
    throw InputError(path + ":" + std::to_string(number) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++number;
    std::istringstream record(line);
    std::string kind;
    if (!(record >> kind) || kind[0] == '#') continue;
    if (kind == "v") {
      double x, y, z;
      if (!(record >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        fail("a vertex needs three finite coordinates");
      primitive.positions.emplace_back(x, y, z);
    } else if (kind == "f") {
      std::vector<uint32_t> polygon;
      std::string corner;
      while (record >> corner) {
        long index = 0;
        try {
          index = std::stol(corner.substr(0, corner.find('/')));
        } catch (const std::exception&) {
          fail("bad face index '" + corner + "'");
        }
        const long count = static_cast<long>(primitive.positions.size());
        if (index < 0) index += count + 1;
        if (index < 1 || index > count) fail("face index " + corner + " out of range");
        polygon.push_back(static_cast<uint32_t>(index - 1));
      }
      if (polygon.size() < 3) fail("a face needs at least three vertices");
      for (size_t k = 1; k + 1 < polygon.size(); ++k)
        primitive.indices.insert(primitive.indices.end(), {polygon[0], polygon[k], polygon[k + 1]});
    }
  }
  if (primitive.indices.empty()) throw InputError(path + ": mesh file has no faces");
  ComputeNormals(&primitive);
  primitive.min = primitive.max = primitive.positions[0];
  for (const glm::vec3& p : primitive.positions) {
    primitive.min = glm::min(primitive.min, p);
    primitive.max = glm::max(primitive.max, p);
  }
  GltfMaterial grey;
  grey.base_color_factor = glm::vec4(0.75f, 0.75f, 0.75f, 1.0f);
  grey.metallic_factor = 0;
  grey.roughness_factor = 0.6f;
  grey.double_sided = true;
  GltfModel model = SingleMeshModel(std::move(primitive), grey, "obj");
  model.path = path;
  return model;
}

GltfModel LoadMeshFile(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" ? LoadObj(path) : LoadGltf(path);
}

}  // namespace handar
