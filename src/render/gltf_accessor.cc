#include "render/gltf_accessor.h"

#include <algorithm>
#include <cstring>

#include "core/errors.h"

namespace handar {

const tinygltf::BufferView* CheckedBufferView(const tinygltf::Model& model, int index,
                                              std::string* problem) {
  if (index < 0 || static_cast<size_t>(index) >= model.bufferViews.size()) {
    *problem = "refers to a missing buffer view";
    return nullptr;
  }
  const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(index)];
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size()) {
    *problem = "refers to a missing buffer";
    return nullptr;
  }
  const size_t length = model.buffers[static_cast<size_t>(view.buffer)].data.size();
  if (view.byteOffset > length || view.byteLength > length - view.byteOffset) {
    *problem = "reads past the end of its buffer (the file is truncated or corrupt)";
    return nullptr;
  }
  return &view;
}
namespace {

double ComponentValue(const unsigned char* p, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return *reinterpret_cast<const int8_t*>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

double Normalise(double value, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return std::max(value / 127.0, -1.0);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return value / 255.0;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return std::max(value / 32767.0, -1.0);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return value / 65535.0;
    default:
      return value;
  }
}

}  // namespace

void GltfAccessorReader::Fail(const std::string& message) const {
  throw InputError("render: model " + path_ + ": " + message);
}

size_t GltfAccessorReader::Count(int index, const std::string& what) const {
  if (index < 0 || index >= static_cast<int>(model_.accessors.size()))
    Fail(what + " refers to missing accessor " + std::to_string(index));
  const tinygltf::Accessor& accessor = model_.accessors[static_cast<size_t>(index)];
  // The readers allocate count elements before ForEach checks them against the buffer, so
  // bound the count first: by the view's bytes (an element is at least one byte), or for an
  // accessor without data (all zeros) by 16M elements.
  const bool in_view =
      accessor.bufferView >= 0 && accessor.bufferView < static_cast<int>(model_.bufferViews.size());
  const size_t limit = in_view
                           ? model_.bufferViews[static_cast<size_t>(accessor.bufferView)].byteLength
                           : (size_t{1} << 24);
  if (accessor.count > limit)
    Fail(what + " (accessor " + std::to_string(index) + ") has count " +
         std::to_string(accessor.count) + ", more than its data holds");
  return accessor.count;
}

int GltfAccessorReader::Components(int index, const std::string& what) const {
  Count(index, what);
  return tinygltf::GetNumComponentsInType(
      static_cast<uint32_t>(model_.accessors[static_cast<size_t>(index)].type));
}

template <typename Visit>
void GltfAccessorReader::ForEach(int index, int components, const std::string& what,
                                 Visit&& visit) const {
  const size_t count = Count(index, what);
  const tinygltf::Accessor& accessor = model_.accessors[static_cast<size_t>(index)];
  const std::string name = what + " (accessor " + std::to_string(index) + ")";
  const int actual = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(accessor.type));
  if (actual != components)
    Fail(name + " has " + std::to_string(actual) + " components, expected " +
         std::to_string(components));
  // glTF's six component types (spec 3.6.2.2); tinygltf also knows INT and DOUBLE, which
  // glTF does not allow (and ComponentValue would read as floats).
  const int type = accessor.componentType;
  const bool gltf_type =
      type == TINYGLTF_COMPONENT_TYPE_BYTE || type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
      type == TINYGLTF_COMPONENT_TYPE_SHORT || type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
      type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT || type == TINYGLTF_COMPONENT_TYPE_FLOAT;
  const int size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(type));
  if (!gltf_type || size <= 0) Fail(name + " has an unknown component type");
  if (accessor.sparse.isSparse) Fail(name + " is sparse (sparse accessors are not supported)");
  if (accessor.bufferView < 0) {  // no data: all zeros (spec 3.6.2.3)
    for (size_t i = 0; i < count; ++i)
      for (int c = 0; c < components; ++c) visit(i, c, 0.0, accessor.componentType, false);
    return;
  }
  std::string problem;
  const tinygltf::BufferView* checked = CheckedBufferView(model_, accessor.bufferView, &problem);
  if (!checked) Fail(name + " " + problem);
  const tinygltf::BufferView& view = *checked;
  const std::vector<unsigned char>& data = model_.buffers[static_cast<size_t>(view.buffer)].data;
  const size_t element = static_cast<size_t>(size) * static_cast<size_t>(components);
  const size_t stride = view.byteStride ? view.byteStride : element;
  // Every sum and product below is checked before it is formed: offsets and counts come
  // from the file and could wrap around.
  const auto past_end = [&] {
    Fail(name + " reads past the end of its buffer (the file is truncated or corrupt)");
  };
  if (accessor.byteOffset > view.byteLength) past_end();
  const size_t room = view.byteLength - accessor.byteOffset;
  if (count > 0 && (element > room || (count - 1) > (room - element) / stride)) past_end();
  const size_t begin = view.byteOffset + accessor.byteOffset;
  for (size_t i = 0; i < count; ++i) {
    const unsigned char* p = data.data() + begin + i * stride;
    for (int c = 0; c < components; ++c)
      visit(i, c, ComponentValue(p + c * size, accessor.componentType), accessor.componentType,
            accessor.normalized);
  }
}

std::vector<float> GltfAccessorReader::Floats(int index, int components,
                                              const std::string& what) const {
  std::vector<float> out(Count(index, what) * static_cast<size_t>(components));
  ForEach(index, components, what, [&](size_t i, int c, double v, int type, bool normalized) {
    out[i * static_cast<size_t>(components) + static_cast<size_t>(c)] =
        static_cast<float>(normalized ? Normalise(v, type) : v);
  });
  return out;
}

std::vector<uint32_t> GltfAccessorReader::Uints(int index, int components,
                                                const std::string& what) const {
  const int type = index >= 0 && index < static_cast<int>(model_.accessors.size())
                       ? model_.accessors[static_cast<size_t>(index)].componentType
                       : 0;
  if (type == TINYGLTF_COMPONENT_TYPE_FLOAT) Fail(what + " must be an integer accessor");
  std::vector<uint32_t> out(Count(index, what) * static_cast<size_t>(components));
  ForEach(index, components, what, [&](size_t i, int c, double v, int, bool) {
    out[i * static_cast<size_t>(components) + static_cast<size_t>(c)] =
        static_cast<uint32_t>(std::max(v, 0.0));
  });
  return out;
}

}  // namespace handar
