// A GLSL 330 core program built from a vertex and a fragment shader file, read at run
// time (shaders/ under the data root). A missing file or a compile or link error is an
// InputError naming the file and quoting the driver's log (docs/renderer.md).
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <unordered_map>

#include "render/gl_api.h"

namespace handar {

class ShaderProgram {
 public:
  // `vertex_path` and `fragment_path` are files; the program is linked with the
  // renderer's fixed attribute locations (gl_mesh.h, AttributeLocation).
  ShaderProgram(const std::string& vertex_path, const std::string& fragment_path);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void Use() const;
  // Uniform setters; a name the linker removed is ignored, as GL does for location -1.
  void Set(const char* name, int value);
  void Set(const char* name, float value);
  void Set(const char* name, const glm::vec2& value);
  void Set(const char* name, const glm::vec3& value);
  void Set(const char* name, const glm::vec4& value);
  void Set(const char* name, const glm::mat3& value);
  void Set(const char* name, const glm::mat4& value);
  void Set(const char* name, const glm::mat4* values, int count);

 private:
  GLint Location(const char* name);

  GLuint program_ = 0;
  std::unordered_map<std::string, GLint> locations_;
};

// Reads a whole text file; InputError naming it when it cannot be read.
std::string ReadShaderFile(const std::string& path);

}  // namespace handar
