#include "render/gltf_mesh.h"

#include <algorithm>

namespace handar {
namespace {

template <typename T, int N>
std::vector<T> Gather(const std::vector<float>& flat) {
  std::vector<T> out(flat.size() / N);
  for (size_t i = 0; i < out.size(); ++i)
    for (int c = 0; c < N; ++c) out[i][c] = flat[i * N + static_cast<size_t>(c)];
  return out;
}

// Triangle-list indices of a strip or fan of `count` vertices given as `order`.
std::vector<uint32_t> ToTriangleList(int mode, const std::vector<uint32_t>& order) {
  std::vector<uint32_t> list;
  for (size_t i = 2; i < order.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
      list.insert(list.end(), {order[0], order[i - 1], order[i]});
    } else if (i % 2 == 0) {  // strips alternate winding (spec 3.7.2.1)
      list.insert(list.end(), {order[i - 2], order[i - 1], order[i]});
    } else {
      list.insert(list.end(), {order[i - 1], order[i - 2], order[i]});
    }
  }
  return list;
}

void ReadAttributes(const tinygltf::Primitive& p, const GltfAccessorReader& reader,
                    const ReportUnsupported& report, GltfPrimitive* out) {
  for (const auto& [name, accessor] : p.attributes) {
    if (name == "POSITION") {
      out->positions = Gather<glm::vec3, 3>(reader.Floats(accessor, 3, name));
    } else if (name == "NORMAL") {
      out->normals = Gather<glm::vec3, 3>(reader.Floats(accessor, 3, name));
    } else if (name == "TEXCOORD_0") {
      out->uv0 = Gather<glm::vec2, 2>(reader.Floats(accessor, 2, name));
    } else if (name == "COLOR_0") {
      if (reader.Components(accessor, name) == 4) {
        out->colors = Gather<glm::vec4, 4>(reader.Floats(accessor, 4, name));
      } else {
        for (const glm::vec3& c : Gather<glm::vec3, 3>(reader.Floats(accessor, 3, name)))
          out->colors.emplace_back(c, 1.0f);
      }
    } else if (name == "JOINTS_0") {
      const std::vector<uint32_t> j = reader.Uints(accessor, 4, name);
      for (size_t i = 0; i + 3 < j.size(); i += 4)
        out->joints.emplace_back(j[i], j[i + 1], j[i + 2], j[i + 3]);
    } else if (name == "WEIGHTS_0") {
      out->weights = Gather<glm::vec4, 4>(reader.Floats(accessor, 4, name));
    } else if (name == "TANGENT") {
      out->tangents = Gather<glm::vec4, 4>(reader.Floats(accessor, 4, name));
    } else {
      report("attribute " + name);
    }
  }
}

void Validate(const GltfPrimitive& p, const GltfAccessorReader& reader, const std::string& where) {
  const size_t n = p.positions.size();
  if (n == 0) reader.Fail(where + " has no POSITION");
  const auto check = [&](size_t size, const char* name) {
    if (size != 0 && size != n)
      reader.Fail(where + ": " + name + " has " + std::to_string(size) + " elements, POSITION " +
                  std::to_string(n));
  };
  check(p.normals.size(), "NORMAL");
  check(p.uv0.size(), "TEXCOORD_0");
  check(p.colors.size(), "COLOR_0");
  check(p.tangents.size(), "TANGENT");
  check(p.joints.size(), "JOINTS_0");
  check(p.weights.size(), "WEIGHTS_0");
  if (p.joints.empty() != p.weights.empty())
    reader.Fail(where + " has JOINTS_0 without WEIGHTS_0 or the reverse");
  for (uint32_t index : p.indices)
    if (index >= n) reader.Fail(where + " has an index past its vertices");
  if ((p.indices.empty() ? n : p.indices.size()) % 3 != 0)
    reader.Fail(where + " is not a whole number of triangles");
}

}  // namespace

void ComputeNormals(GltfPrimitive* p) {
  p->normals.assign(p->positions.size(), glm::vec3(0.0f));
  const size_t count = p->indices.empty() ? p->positions.size() : p->indices.size();
  const auto vertex = [&](size_t k) { return p->indices.empty() ? k : p->indices[k]; };
  for (size_t k = 0; k + 2 < count; k += 3) {
    const size_t a = vertex(k), b = vertex(k + 1), c = vertex(k + 2);
    const glm::vec3 n =
        glm::cross(p->positions[b] - p->positions[a], p->positions[c] - p->positions[a]);
    for (size_t v : {a, b, c}) p->normals[v] += n;
  }
  for (glm::vec3& n : p->normals) {
    const float length = glm::length(n);
    n = length > 0 ? n / length : glm::vec3(0, 0, 1);
  }
}

void ComputeTangents(GltfPrimitive* p) {
  const size_t n = p->positions.size();
  std::vector<glm::vec3> du(n, glm::vec3(0.0f)), dv(n, glm::vec3(0.0f));
  const size_t count = p->indices.empty() ? n : p->indices.size();
  const auto vertex = [&](size_t k) { return p->indices.empty() ? k : p->indices[k]; };
  for (size_t k = 0; k + 2 < count; k += 3) {
    const size_t a = vertex(k), b = vertex(k + 1), c = vertex(k + 2);
    const glm::vec3 e1 = p->positions[b] - p->positions[a], e2 = p->positions[c] - p->positions[a];
    const glm::vec2 t1 = p->uv0[b] - p->uv0[a], t2 = p->uv0[c] - p->uv0[a];
    const float det = t1.x * t2.y - t2.x * t1.y;
    if (std::abs(det) < 1e-12f) continue;
    const glm::vec3 along_u = (e1 * t2.y - e2 * t1.y) / det;
    const glm::vec3 along_v = (e2 * t1.x - e1 * t2.x) / det;
    for (size_t v : {a, b, c}) du[v] += along_u, dv[v] += along_v;
  }
  p->tangents.resize(n);
  for (size_t v = 0; v < n; ++v) {
    const glm::vec3& normal = p->normals[v];
    glm::vec3 t = du[v] - normal * glm::dot(normal, du[v]);
    if (glm::length(t) < 1e-12f) {  // no UV gradient: any direction across the normal
      t = glm::cross(normal, std::abs(normal.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
    }
    t = glm::normalize(t);
    const float w = glm::dot(glm::cross(normal, t), -dv[v]) < 0 ? -1.0f : 1.0f;
    p->tangents[v] = glm::vec4(t, w);
  }
}

GltfMesh ConvertMesh(const tinygltf::Mesh& mesh, const GltfAccessorReader& reader,
                     const std::vector<GltfMaterial>& materials, const ReportUnsupported& report) {
  GltfMesh out;
  out.name = mesh.name;
  for (size_t k = 0; k < mesh.primitives.size(); ++k) {
    const tinygltf::Primitive& p = mesh.primitives[k];
    const std::string where = "mesh " + mesh.name + " primitive " + std::to_string(k);
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      report("primitive mode " + std::to_string(mode) + " (points and lines are not drawn)");
      continue;
    }
    if (!p.targets.empty()) report("morph targets");
    GltfPrimitive primitive;
    ReadAttributes(p, reader, report, &primitive);
    if (p.indices >= 0) primitive.indices = reader.Uints(p.indices, 1, where + " indices");
    if (mode != TINYGLTF_MODE_TRIANGLES) {
      std::vector<uint32_t> order = primitive.indices;
      if (order.empty())
        for (uint32_t i = 0; i < primitive.positions.size(); ++i) order.push_back(i);
      primitive.indices = ToTriangleList(mode, order);
    }
    if (p.material >= static_cast<int>(materials.size())) reader.Fail(where + ": missing material");
    primitive.material = p.material;
    Validate(primitive, reader, where);
    if (primitive.normals.empty()) ComputeNormals(&primitive);
    const bool normal_mapped =
        p.material >= 0 && materials[static_cast<size_t>(p.material)].normal.texture >= 0;
    if (normal_mapped && primitive.tangents.empty() && !primitive.uv0.empty())
      ComputeTangents(&primitive);
    primitive.min = primitive.max = primitive.positions[0];
    for (const glm::vec3& v : primitive.positions) {
      primitive.min = glm::min(primitive.min, v);
      primitive.max = glm::max(primitive.max, v);
    }
    out.primitives.push_back(std::move(primitive));
  }
  return out;
}

}  // namespace handar
