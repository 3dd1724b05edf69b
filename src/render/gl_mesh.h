// A vertex array with its buffers (RAII): attribute arrays at the renderer's fixed
// locations and optional 32-bit indices. Used for model primitives and overlays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "render/gl_api.h"

namespace handar {

// Attribute locations shared by every shader (bound before linking).
enum AttributeLocation : int {
  kPositionAttribute = 0,
  kNormalAttribute = 1,
  kUv0Attribute = 2,
  kColorAttribute = 3,
  kJointsAttribute = 4,
  kWeightsAttribute = 5,
  kTangentAttribute = 6,
  kAttributeCount = 7,
};
inline constexpr std::pair<int, const char*> kAttributeNames[] = {
    {kPositionAttribute, "a_position"}, {kNormalAttribute, "a_normal"},
    {kUv0Attribute, "a_uv0"},           {kColorAttribute, "a_color"},
    {kJointsAttribute, "a_joints"},     {kWeightsAttribute, "a_weights"},
    {kTangentAttribute, "a_tangent"}};

class GlMesh {
 public:
  GlMesh();
  ~GlMesh();
  GlMesh(const GlMesh&) = delete;
  GlMesh& operator=(const GlMesh&) = delete;

  // `count` elements of `components` floats (or unsigned shorts, read as integers).
  void SetFloats(int location, int components, const float* data, size_t count);
  void SetUshorts(int location, int components, const uint16_t* data, size_t count);
  void SetIndices(const std::vector<uint32_t>& indices);
  bool has(int location) const { return buffers_[location] != 0; }
  // For attribute-less draws (vertices generated from gl_VertexID).
  void set_vertex_count(size_t count) { vertices_ = count; }
  // Draws the indices, or the first `vertices` vertices when there are none.
  void Draw() const;

 private:
  GLuint Buffer(int location, size_t bytes, const void* data);

  GLuint vao_ = 0, index_buffer_ = 0;
  GLuint buffers_[kAttributeCount] = {};
  size_t vertices_ = 0, indices_ = 0;
};

}  // namespace handar
