#include "render/gl_mesh.h"

namespace handar {

GlMesh::GlMesh() { gl::GenVertexArrays(1, &vao_); }

GlMesh::~GlMesh() {
  for (GLuint& b : buffers_)
    if (b) gl::DeleteBuffers(1, &b);
  if (index_buffer_) gl::DeleteBuffers(1, &index_buffer_);
  gl::DeleteVertexArrays(1, &vao_);
}

GLuint GlMesh::Buffer(int location, size_t bytes, const void* data) {
  gl::BindVertexArray(vao_);
  GLuint& buffer = buffers_[location];
  if (!buffer) gl::GenBuffers(1, &buffer);
  gl::BindBuffer(GL_ARRAY_BUFFER, buffer);
  gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data, GL_DYNAMIC_DRAW);
  gl::EnableVertexAttribArray(static_cast<GLuint>(location));
  return buffer;
}

void GlMesh::SetFloats(int location, int components, const float* data, size_t count) {
  Buffer(location, count * components * sizeof(float), data);
  gl::VertexAttribPointer(static_cast<GLuint>(location), components, GL_FLOAT, GL_FALSE, 0,
                          nullptr);
  vertices_ = location == kPositionAttribute ? count : vertices_;
  gl::BindVertexArray(0);
}

void GlMesh::SetUshorts(int location, int components, const uint16_t* data, size_t count) {
  Buffer(location, count * components * sizeof(uint16_t), data);
  gl::VertexAttribIPointer(static_cast<GLuint>(location), components, GL_UNSIGNED_SHORT, 0,
                           nullptr);
  gl::BindVertexArray(0);
}

void GlMesh::SetIndices(const std::vector<uint32_t>& indices) {
  gl::BindVertexArray(vao_);
  if (!index_buffer_) gl::GenBuffers(1, &index_buffer_);
  gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer_);
  gl::BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * 4),
                 indices.data(), GL_STATIC_DRAW);
  indices_ = indices.size();
  gl::BindVertexArray(0);
}

void GlMesh::Draw() const {
  gl::BindVertexArray(vao_);
  if (indices_)
    gl::DrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices_), GL_UNSIGNED_INT, nullptr);
  else if (vertices_)
    gl::DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices_));
  gl::BindVertexArray(0);
}

}  // namespace handar
