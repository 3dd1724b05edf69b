// What a live recording sees: the frame with its skin mask and a status line, in a GLFW
// window when a display exists, else as a line on stderr about once a second. The
// recorder of gesture templates shows it so the user can fix light and framing.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace handar {

class RenderContext;
class Renderer;

class MaskPreview {
 public:
  // Opens a window titled `title` when DISPLAY or WAYLAND_DISPLAY is set and a window can
  // be made; otherwise (or when `windowed` is false) writes text.
  MaskPreview(const std::string& title, bool windowed);
  ~MaskPreview();

  // bgr: the frame; mask: its skin mask (any size, 8-bit); t: the frame time, seconds.
  void Show(const cv::Mat& bgr, const cv::Mat& mask, const std::string& status, double t);
  // False once the user closed the window.
  bool IsOpen() const;
  bool windowed() const { return renderer_ != nullptr; }

 private:
  std::string title_;
  std::unique_ptr<RenderContext> context_;
  std::unique_ptr<Renderer> renderer_;
  cv::Mat mask_, view_;
  double last_line_t_ = -1e9;
};

}  // namespace handar
