// Skin segmentation in YCbCr, eq. 1-2 of 004: a pixel is skin when its chrominance
// (Cb, Cr) lies in a box; luminance is ignored so brightness changes do not matter.
// The box printed in eq. 2 does not contain skin under eq. 1 with the usual +128
// offset (skin has Cb < 128), so the defaults were measured on the sign-digit photos
// (README, "Skin model"). Beyond the paper, an optional adaptive model learns the mean
// and spread of (Cb, Cr) over the confident core of the hand, updated slowly, and
// classifies with the box they give (kept inside the static box grown by a margin),
// so it follows changing light at the same cost per pixel.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "core/params.h"

namespace handar {

struct SkinParams {
  // Chrominance box with +128 offset (eq. 2 ranges, re-measured).
  int cb_min = 77;
  int cb_max = 127;
  int cr_min = 134;
  int cr_max = 173;
  // Morphological clean-up; radii in pixels for a 480-line frame, scaled to the frame.
  double open_radius = 1.5;
  double close_radius = 1.6;
  // Adaptive chrominance model (beyond the paper).
  bool adaptive = false;
  double adaptive_rate = 0.05;    // weight of the newest frame in the running model
  double adaptive_sigma = 2.5;    // half-width of the learned box, standard deviations
  double adaptive_margin = 12.0;  // the learned box stays in the static box grown by this
  int adaptive_min_pixels = 200;  // fewer core pixels than this: no update

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("cb_min", self.cb_min, IntRange{0, 255}, "lowest Cb of skin (eq. 2, +128 offset)");
    v("cb_max", self.cb_max, IntRange{0, 255}, "highest Cb of skin");
    v("cr_min", self.cr_min, IntRange{0, 255}, "lowest Cr of skin");
    v("cr_max", self.cr_max, IntRange{0, 255}, "highest Cr of skin");
    v("open_radius", self.open_radius, RealRange{0, 20}, "opening radius, px at 480 lines");
    v("close_radius", self.close_radius, RealRange{0, 20}, "closing radius, px at 480 lines");
    v("adaptive", self.adaptive, "learn the skin chrominance from the tracked hand");
    v("adaptive_rate", self.adaptive_rate, RealRange{0, 1}, "running-model update weight");
    v("adaptive_sigma", self.adaptive_sigma, RealRange{0.5, 10},
      "learned box half-width, standard deviations");
    v("adaptive_margin", self.adaptive_margin, RealRange{0, 128},
      "growth of the static box that bounds the learned one");
    v("adaptive_min_pixels", self.adaptive_min_pixels, IntRange{1, 1 << 30},
      "core pixels needed for an update");
  }
  void CheckConsistency(const std::string& section) const;
};

// Scale factor from the 480-line reference frame to a frame of `rows` lines.
double FrameScale(int rows);

class SkinSegmenter {
 public:
  explicit SkinSegmenter(const SkinParams& params);

  // bgr: CV_8UC3. mask: CV_8UC1, 255 on skin, cleaned by opening and closing.
  void Process(const cv::Mat& bgr, cv::Mat* mask);

  // Adaptive model: learns from the pixels of `bgr` under `core` (CV_8UC1, same size
  // or an ROI of it at `offset`). No-op when adaptive is off.
  void Adapt(const cv::Mat& bgr, const cv::Mat& core, cv::Point offset);

  const SkinParams& params() const { return params_; }
  // Mean (Cb, Cr) of the adaptive model and the box in use, for the HUD and tests.
  cv::Vec2d model_mean() const { return mean_; }
  cv::Vec4i box() const { return {box_.cb_min, box_.cb_max, box_.cr_min, box_.cr_max}; }
  bool model_learned() const { return learned_; }

 private:
  void SetBoxModel();
  void SetAdaptiveModel();
  void Classify(const cv::Mat& bgr, cv::Mat* mask) const;
  // The vectorised part of a row; returns how many pixels it classified.
  int ClassifyRowSimd(const uint8_t* bgr, int cols, uint8_t* mask) const;
  void CleanUp(cv::Mat* mask);

  SkinParams params_;
  struct Box {
    int cb_min, cb_max, cr_min, cr_max;
  } box_{};
  cv::Mat scratch_;
  cv::Mat open_kernel_, close_kernel_;
  int kernel_rows_ = -1;  // frame height the kernels were built for
  bool learned_ = false;
  cv::Vec2d mean_{0, 0};
  cv::Vec2d variance_{0, 0};
};

}  // namespace handar
