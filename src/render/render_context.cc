#include "render/render_context.h"

#include <opencv2/core.hpp>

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

void RenderContext::ReadBuffer(unsigned format, unsigned type, int cv_type, const char* what,
                               cv::Mat* out) {
  const cv::Size s = size();
  flipped_.create(s, cv_type);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(0, 0, s.width, s.height, format, type, flipped_.data);
  gl::CheckError(what);
  // GL rows run bottom to top, image rows top to bottom.
  cv::flip(flipped_, *out, 0);
}

void RenderContext::ReadColor(cv::Mat* bgr) {
  ReadBuffer(GL_BGR, GL_UNSIGNED_BYTE, CV_8UC3, "reading the colour buffer", bgr);
}

void RenderContext::ReadDepth(cv::Mat* depth) {
  ReadBuffer(GL_DEPTH_COMPONENT, GL_FLOAT, CV_32FC1, "reading the depth buffer", depth);
}

void CheckRenderSize(cv::Size size, int max_side) {
  if (size.width <= 0 || size.height <= 0 || size.width > max_side || size.height > max_side)
    throw InputError("render: framebuffer size " + std::to_string(size.width) + "x" +
                     std::to_string(size.height) + " is outside 1.." + std::to_string(max_side));
}

}  // namespace handar
