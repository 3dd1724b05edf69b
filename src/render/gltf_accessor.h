// Typed reads of glTF accessors (spec 3.6.2): strides, component types, normalised
// integers, with every offset checked against its buffer so a corrupt file is an
// error and never an out-of-bounds read. Internal to gltf_model.cc.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <string>
#include <vector>

namespace handar {

// Buffer view `index` of `model` when it and its buffer exist and the view lies inside the
// buffer (offset and length checked without wrapping); else null, with `problem` saying why
// ("refers to a missing buffer view", ...).
const tinygltf::BufferView* CheckedBufferView(const tinygltf::Model& model, int index,
                                              std::string* problem);

class GltfAccessorReader {
 public:
  GltfAccessorReader(const tinygltf::Model& model, const std::string& path)
      : model_(model), path_(path) {}

  // Accessor `index` as `components` floats per element; integer components are
  // normalised to [0, 1] or [-1, 1] when the accessor says so. `what` names it in errors.
  std::vector<float> Floats(int index, int components, const std::string& what) const;
  // Accessor `index` as unsigned integers (indices, joints); float types are an error.
  std::vector<uint32_t> Uints(int index, int components, const std::string& what) const;
  // Element count of accessor `index`.
  size_t Count(int index, const std::string& what) const;
  // Components per element of accessor `index` (3 for VEC3, ...).
  int Components(int index, const std::string& what) const;

  // Throws InputError "render: model <path>: <message>".
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  template <typename Visit>
  void ForEach(int index, int components, const std::string& what, Visit&& visit) const;

  const tinygltf::Model& model_;
  const std::string& path_;
};

}  // namespace handar
