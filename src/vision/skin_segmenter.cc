#include "vision/skin_segmenter.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace handar {
namespace {

// Eq. 1 in 16.16 fixed point, with the +128 offset and rounding folded into one constant.
constexpr int kFix = 16;
constexpr int kRound = (128 << kFix) + (1 << (kFix - 1));
constexpr int kCbR = -11059, kCbG = -21709, kCbB = 32768;  // -0.16874, -0.33126, 0.5
constexpr int kCrR = 32768, kCrG = -27439, kCrB = -5329;   // 0.5, -0.41869, -0.081313

cv::Mat DiskKernel(double radius) {
  const int r = std::max(0, static_cast<int>(std::lround(radius)));
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
}

}  // namespace

void SkinParams::CheckConsistency(const std::string& section) const {
  if (cb_min > cb_max)
    throw InputError("config: " + section + ".cb_min must not exceed " + section + ".cb_max");
  if (cr_min > cr_max)
    throw InputError("config: " + section + ".cr_min must not exceed " + section + ".cr_max");
}

double FrameScale(int rows) { return rows / 480.0; }

SkinSegmenter::SkinSegmenter(const SkinParams& params) : params_(params) {
  ValidateParams(params_, "skin");
  BuildBoxTable();
}

void SkinSegmenter::BuildBoxTable() {
  for (int cb = 0; cb < 256; ++cb)
    for (int cr = 0; cr < 256; ++cr) {
      const bool skin = cb >= params_.cb_min && cb <= params_.cb_max && cr >= params_.cr_min &&
                        cr <= params_.cr_max;
      table_[cb * 256 + cr] = skin ? 255 : 0;
    }
}

void SkinSegmenter::BuildAdaptiveTable() {
  const cv::Matx22d inverse = covariance_.inv();
  const double limit = params_.adaptive_sigma * params_.adaptive_sigma;
  const double m = params_.adaptive_margin;
  for (int cb = 0; cb < 256; ++cb)
    for (int cr = 0; cr < 256; ++cr) {
      const cv::Vec2d d(cb - mean_[0], cr - mean_[1]);
      const double mahalanobis2 = d.dot(inverse * d);
      const bool in_box = cb >= params_.cb_min - m && cb <= params_.cb_max + m &&
                          cr >= params_.cr_min - m && cr <= params_.cr_max + m;
      table_[cb * 256 + cr] = (in_box && mahalanobis2 <= limit) ? 255 : 0;
    }
}

void SkinSegmenter::Classify(const cv::Mat& bgr, cv::Mat* mask) const {
  mask->create(bgr.size(), CV_8UC1);
  const uint8_t* table = table_.data();
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* in = bgr.ptr<uint8_t>(y);
    uint8_t* out = mask->ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, in += 3) {
      const int b = in[0], g = in[1], r = in[2];
      const int cb = (kCbR * r + kCbG * g + kCbB * b + kRound) >> kFix;
      const int cr = (kCrR * r + kCrG * g + kCrB * b + kRound) >> kFix;
      out[x] = table[(std::clamp(cb, 0, 255) << 8) | std::clamp(cr, 0, 255)];
    }
  }
}

void SkinSegmenter::CleanUp(cv::Mat* mask) {
  if (kernel_rows_ != mask->rows) {
    const double scale = FrameScale(mask->rows);
    open_kernel_ = DiskKernel(params_.open_radius * scale);
    close_kernel_ = DiskKernel(params_.close_radius * scale);
    kernel_rows_ = mask->rows;
  }
  if (open_kernel_.rows > 1) cv::morphologyEx(*mask, *mask, cv::MORPH_OPEN, open_kernel_);
  if (close_kernel_.rows > 1) cv::morphologyEx(*mask, *mask, cv::MORPH_CLOSE, close_kernel_);
}

void SkinSegmenter::Process(const cv::Mat& bgr, cv::Mat* mask) {
  CV_Assert(bgr.type() == CV_8UC3);
  Classify(bgr, mask);
  CleanUp(mask);
}

void SkinSegmenter::Adapt(const cv::Mat& bgr, const cv::Mat& core, cv::Point offset) {
  if (!params_.adaptive) return;
  CV_Assert(core.type() == CV_8UC1);
  double n = 0;
  cv::Vec2d sum(0, 0);
  cv::Matx22d sum_sq(0, 0, 0, 0);
  for (int y = 0; y < core.rows; ++y) {
    const uint8_t* c = core.ptr<uint8_t>(y);
    const uint8_t* in = bgr.ptr<uint8_t>(y + offset.y) + 3 * offset.x;
    for (int x = 0; x < core.cols; ++x, in += 3) {
      if (!c[x]) continue;
      const int b = in[0], g = in[1], r = in[2];
      const cv::Vec2d v((kCbR * r + kCbG * g + kCbB * b + kRound) >> kFix,
                        (kCrR * r + kCrG * g + kCrB * b + kRound) >> kFix);
      n += 1;
      sum += v;
      sum_sq += v * v.t();
    }
  }
  if (n < params_.adaptive_min_pixels) return;
  const cv::Vec2d mean = sum / n;
  cv::Matx22d covariance = sum_sq * (1.0 / n) - mean * mean.t();
  covariance(0, 0) += 1.0;  // quantisation floor: never a degenerate ellipse
  covariance(1, 1) += 1.0;
  const double a = learned_ ? params_.adaptive_rate : 1.0;
  mean_ = (1 - a) * mean_ + a * mean;
  covariance_ = (1 - a) * covariance_ + a * covariance;
  learned_ = true;
  BuildAdaptiveTable();
}

}  // namespace handar
