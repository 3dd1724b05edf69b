#include "render/gl_api.h"

#include <cstdio>
#include <string>

#include "core/errors.h"

namespace handar::gl {

#define HANDAR_GL_DEFINE(type, name) type name = nullptr;
HANDAR_GL_FUNCTIONS(HANDAR_GL_DEFINE)
#undef HANDAR_GL_DEFINE

void LoadFunctions(ProcAddressFn get_proc) {
#define HANDAR_GL_LOAD(type, name)                                          \
  name = reinterpret_cast<type>(get_proc("gl" #name));                      \
  if (!name)                                                                \
    throw RuntimeFailure("render: the OpenGL implementation lacks gl" #name \
                         " (OpenGL 3.3 core is required)");
  HANDAR_GL_FUNCTIONS(HANDAR_GL_LOAD)
#undef HANDAR_GL_LOAD
}

void CheckError(const char* what) {
  const GLenum error = GetError();
  if (error == GL_NO_ERROR) return;
  while (GetError() != GL_NO_ERROR) {
  }
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", error);
  throw RuntimeFailure(std::string("render: ") + what + ": GL error " + code);
}

}  // namespace handar::gl
