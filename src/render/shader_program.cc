#include "render/shader_program.h"

#include <fstream>
#include <glm/gtc/type_ptr.hpp>
#include <sstream>
#include <vector>

#include "core/errors.h"
#include "render/gl_mesh.h"

namespace handar {
namespace {

std::string ShaderLog(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program)
    gl::GetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  else
    gl::GetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<size_t>(std::max(length, 1)), '\0');
  if (is_program)
    gl::GetProgramInfoLog(object, length, nullptr, log.data());
  else
    gl::GetShaderInfoLog(object, length, nullptr, log.data());
  std::string text(log.data());
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

GLuint Compile(GLenum stage, const std::string& path) {
  const std::string source = ReadShaderFile(path);
  const GLuint shader = gl::CreateShader(stage);
  const char* text = source.c_str();
  gl::ShaderSource(shader, 1, &text, nullptr);
  gl::CompileShader(shader);
  GLint ok = GL_FALSE;
  gl::GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = ShaderLog(shader, false);
    gl::DeleteShader(shader);
    throw InputError("render: shader " + path + " does not compile: " + log);
  }
  return shader;
}

}  // namespace

std::string ReadShaderFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("render: cannot read shader file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().empty()) throw InputError("render: shader file " + path + " is empty");
  return text.str();
}

ShaderProgram::ShaderProgram(const std::string& vertex_path, const std::string& fragment_path) {
  const GLuint vertex = Compile(GL_VERTEX_SHADER, vertex_path);
  GLuint fragment = 0;
  try {
    fragment = Compile(GL_FRAGMENT_SHADER, fragment_path);
  } catch (...) {
    gl::DeleteShader(vertex);
    throw;
  }
  program_ = gl::CreateProgram();
  gl::AttachShader(program_, vertex);
  gl::AttachShader(program_, fragment);
  for (const auto& [location, name] : kAttributeNames)
    gl::BindAttribLocation(program_, static_cast<GLuint>(location), name);
  gl::LinkProgram(program_);
  gl::DeleteShader(vertex);
  gl::DeleteShader(fragment);
  GLint ok = GL_FALSE;
  gl::GetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = ShaderLog(program_, true);
    gl::DeleteProgram(program_);
    throw InputError("render: shaders " + vertex_path + " + " + fragment_path +
                     " do not link: " + log);
  }
}

ShaderProgram::~ShaderProgram() { gl::DeleteProgram(program_); }

void ShaderProgram::Use() const { gl::UseProgram(program_); }

GLint ShaderProgram::Location(const char* name) {
  auto it = locations_.find(name);
  if (it == locations_.end())
    it = locations_.emplace(name, gl::GetUniformLocation(program_, name)).first;
  return it->second;
}

void ShaderProgram::Set(const char* name, int value) { gl::Uniform1i(Location(name), value); }
void ShaderProgram::Set(const char* name, float value) { gl::Uniform1f(Location(name), value); }
void ShaderProgram::Set(const char* name, const glm::vec2& value) {
  gl::Uniform2f(Location(name), value.x, value.y);
}
void ShaderProgram::Set(const char* name, const glm::vec3& value) {
  gl::Uniform3fv(Location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::Set(const char* name, const glm::vec4& value) {
  gl::Uniform4fv(Location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::Set(const char* name, const glm::mat3& value) {
  gl::UniformMatrix3fv(Location(name), 1, GL_FALSE, glm::value_ptr(value));
}
void ShaderProgram::Set(const char* name, const glm::mat4& value) {
  gl::UniformMatrix4fv(Location(name), 1, GL_FALSE, glm::value_ptr(value));
}
void ShaderProgram::Set(const char* name, const glm::mat4* values, int count) {
  gl::UniformMatrix4fv(Location(name), count, GL_FALSE, glm::value_ptr(values[0]));
}

}  // namespace handar
