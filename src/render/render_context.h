// A place to draw with OpenGL 3.3 core: an off-screen OSMesa buffer (llvmpipe, for the
// headless regression and benchmarks) or a GLFW window (live demo). The draw code is
// the same for both; only context creation, presenting and proc-address lookup differ
// (docs/renderer.md).
//
// One backend per process: Mesa's OSMesa and GLX share libglapi's current-context
// state, and swapping a GLX window after an OSMesa context was made current crashes
// inside the driver (seen with Mesa 22.3, Debian 12).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handar {

class RenderContext {
 public:
  virtual ~RenderContext() = default;
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;

  // Makes this context current on the calling thread and points the GL table at it;
  // a no-op when it already is.
  void MakeCurrent();
  // Size of the default framebuffer in pixels.
  virtual cv::Size size() const = 0;
  // Resizes the framebuffer; a zero or negative size is an InputError.
  virtual void Resize(cv::Size size) = 0;
  // Shows the frame (window: swap buffers) or waits for it to finish (off-screen).
  virtual void Present() = 0;
  // False once the user closed the window; always true off-screen.
  virtual bool IsOpen() const { return true; }
  // Keys pressed since the last call, in order (windows only; off-screen none): ASCII
  // lower case for letters, digits and punctuation, 27 for Escape.
  virtual void TakeKeys(std::vector<int>* keys) { keys->clear(); }

  // Colour of the frame just drawn (before Present), top row first, BGR8.
  void ReadColor(cv::Mat* bgr);
  // Window-space depth in [0, 1] of the frame just drawn, top row first, CV_32F.
  void ReadDepth(cv::Mat* depth);

 protected:
  RenderContext() = default;
  // Loads the GL table from `get_proc` unless it was last loaded from the same source.
  static void UseProcAddress(void* (*get_proc)(const char*));
  // The backend's make-current; called by MakeCurrent when another context (or none)
  // is current.
  virtual void Bind() = 0;
  // Forgets that this context is current, so the next MakeCurrent binds again (after
  // the backend replaced its framebuffer, or before the context is destroyed).
  void Unbind();

 private:
  // glReadPixels of the whole frame in `format`/`type` into read_ (`cv_type`), bottom
  // row first as GL has it; `what` names the read in a GL error.
  void ReadBuffer(unsigned format, unsigned type, int cv_type, const char* what);

  cv::Mat read_, bgr_;  // read-back scratch, reused frame to frame
};

// Off-screen core-profile 3.3 context on llvmpipe. Pins llvmpipe to one thread
// (LP_NUM_THREADS, unless set by the user) so renders are identical run to run.
std::unique_ptr<RenderContext> CreateOsmesaContext(cv::Size size);

// A window with a core-profile 3.3 context; RuntimeFailure without a display.
std::unique_ptr<RenderContext> CreateGlfwContext(cv::Size size, const std::string& title,
                                                 bool visible = true);

// Throws InputError unless both sides are positive and at most `max_side`.
void CheckRenderSize(cv::Size size, int max_side);

}  // namespace handar
