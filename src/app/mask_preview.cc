#include "app/mask_preview.h"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "render/render_context.h"
#include "render/renderer.h"

namespace handar {

MaskPreview::MaskPreview(const std::string& title, bool windowed) : title_(title) {
  if (!windowed || !(std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY"))) return;
  try {
    context_ = CreateGlfwContext(cv::Size(640, 480), title);
    renderer_ = std::make_unique<Renderer>(context_.get());
  } catch (const Error& e) {
    renderer_.reset();
    context_.reset();
    std::cerr << "handar: no preview window (" << e.what() << "); the mask is described here\n";
  }
}

MaskPreview::~MaskPreview() = default;

bool MaskPreview::IsOpen() const { return !context_ || context_->IsOpen(); }

void MaskPreview::Show(const cv::Mat& bgr, const cv::Mat& mask, const std::string& status,
                       double t) {
  cv::resize(mask, mask_, bgr.size(), 0, 0, cv::INTER_NEAREST);
  if (!renderer_) {
    // Without a window: a line a second, with the share of the frame the mask covers.
    if (t - last_line_t_ < 1.0) return;
    last_line_t_ = t;
    const double skin = 100.0 * cv::countNonZero(mask_) / std::max<double>(1, mask_.total());
    std::cerr << "handar: " << title_ << ": t " << std::fixed << std::setprecision(1) << t
              << " s, skin " << std::setprecision(0) << skin << " % of the frame, " << status
              << "\n";
    std::cerr.unsetf(std::ios::floatfield);
    return;
  }
  // Skin in its own colours, the rest dimmed to a quarter; the status on top.
  view_ = bgr * 0.25;
  bgr.copyTo(view_, mask_);
  const double scale = std::max(0.5, view_.cols / 640.0);
  cv::putText(view_, status, cv::Point(10, static_cast<int>(30 * scale)), cv::FONT_HERSHEY_SIMPLEX,
              0.8 * scale, cv::Scalar(0, 255, 255), static_cast<int>(std::ceil(2 * scale)));
  renderer_->BeginFrame(view_);
  renderer_->EndFrame();
  context_->Present();
}

}  // namespace handar
