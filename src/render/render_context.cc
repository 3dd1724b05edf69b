#include "render/render_context.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "render/gl_api.h"

namespace handar {

void RenderContext::UseProcAddress(void* (*get_proc)(const char*)) {
  static void* (*loaded_from)(const char*) = nullptr;
  if (loaded_from == get_proc) return;
  gl::LoadFunctions(get_proc);
  loaded_from = get_proc;
}

namespace {
thread_local const RenderContext* current_context = nullptr;
}  // namespace

void RenderContext::MakeCurrent() {
  if (current_context == this) return;
  Bind();
  current_context = this;
}

void RenderContext::Unbind() {
  if (current_context == this) current_context = nullptr;
}

void RenderContext::ReadBuffer(unsigned format, unsigned type, int cv_type, const char* what) {
  const cv::Size s = size();
  read_.create(s, cv_type);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(0, 0, s.width, s.height, format, type, read_.data);
  gl::CheckError(what);
}

void RenderContext::ReadColor(cv::Mat* bgr) {
  // Read in the framebuffer's own layout, which the driver copies row by row, and
  // reorder with OpenCV: asked for GL_BGR, Mesa converts every pixel in a generic path
  // (seen in perf over bench/live_soak as time inside libOSMesa, outside the shaders).
  GLint format = 0, type = 0;
  gl::GetIntegerv(GL_IMPLEMENTATION_COLOR_READ_FORMAT, &format);
  gl::GetIntegerv(GL_IMPLEMENTATION_COLOR_READ_TYPE, &type);
  // A context without the query (GL_ARB_ES2_compatibility) reports an invalid enum: forget
  // it, the frame is then read as RGBA. GL keeps at most one flag per error kind, so a few
  // reads clear them all (a lost context could report one for ever: do not loop on it).
  for (int i = 0; i < 8 && gl::GetError() != GL_NO_ERROR; ++i) {
  }
  const bool bgra = format == GL_BGRA && type == GL_UNSIGNED_BYTE;
  ReadBuffer(bgra ? GL_BGRA : GL_RGBA, GL_UNSIGNED_BYTE, CV_8UC4, "reading the colour buffer");
  cv::cvtColor(read_, bgr_, bgra ? cv::COLOR_BGRA2BGR : cv::COLOR_RGBA2BGR);
  // GL rows run bottom to top, image rows top to bottom.
  cv::flip(bgr_, *bgr, 0);
}

void RenderContext::ReadDepth(cv::Mat* depth) {
  ReadBuffer(GL_DEPTH_COMPONENT, GL_FLOAT, CV_32FC1, "reading the depth buffer");
  cv::flip(read_, *depth, 0);
}

void CheckRenderSize(cv::Size size, int max_side) {
  if (size.width <= 0 || size.height <= 0 || size.width > max_side || size.height > max_side)
    throw InputError("render: framebuffer size " + std::to_string(size.width) + "x" +
                     std::to_string(size.height) + " is outside 1.." + std::to_string(max_side));
}

}  // namespace handar
