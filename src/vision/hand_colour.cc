#include "vision/hand_colour.h"

#include <algorithm>

#include "core/image_buffer.h"
#include "vision/capsule.h"
#include "vision/ycbcr.h"

namespace handar {

HandColour::HandColour(const HandColourParams& params, cv::Vec4i box) : params_(params) {
  ValidateParams(params_, "hand_colour");
  const int m = params_.margin;
  bounds_ = {std::max(0, box[0] - m), std::min(255, box[1] + m), std::max(0, box[2] - m),
             std::min(255, box[3] + m)};
  table_ = cv::Mat::zeros(256, 256, CV_8UC1);
}

void HandColour::Forget() {
  learned_ = false;
  idle_frames_ = 0;
  hand_.fill(0);
  background_.fill(0);
  table_.setTo(0);
}

void HandColour::Tick() {
  if (learned_ && ++idle_frames_ > params_.forget_frames) Forget();
}

bool HandColour::Learn(const cv::Mat& bgr, const Hand& hand, float scale, const cv::Mat& region,
                       cv::Point offset) {
  CV_Assert(bgr.type() == CV_8UC3 && region.type() == CV_8UC1);
  if (!params_.enabled || hand.palm_radius <= 0) return false;
  for (cv::Mat* m : {&core_, &exclude_}) {
    m->create(bgr.size(), CV_8UC1);
    SetZero(m);
  }
  FillSkeleton(hand, {params_.core_palm, params_.core_finger, 0, 0}, scale, &core_);
  FillSkeleton(hand, {params_.exclude_palm, params_.exclude_finger, params_.exclude_arm, 20}, scale,
               &exclude_);
  const auto bin = [](const uint8_t* p) {
    return (ycbcr::Cb(p[0], p[1], p[2]) >> kShift) * kBins + (ycbcr::Cr(p[0], p[1], p[2]) >> kShift);
  };
  counts_.fill(0);
  long core_pixels = 0;
  for (int y = std::max(0, -offset.y); y < std::min(region.rows, bgr.rows - offset.y); ++y) {
    const uint8_t* r = region.ptr<uint8_t>(y);
    const uint8_t* c = core_.ptr<uint8_t>(y + offset.y);
    const uint8_t* in = bgr.ptr<uint8_t>(y + offset.y);
    for (int x = std::max(0, -offset.x); x < std::min(region.cols, bgr.cols - offset.x); ++x) {
      if (!r[x] || !c[x + offset.x]) continue;
      counts_[bin(in + 3 * (x + offset.x))] += 1;
      ++core_pixels;
    }
  }
  if (core_pixels < params_.min_core_pixels) return false;
  rest_.fill(0);
  long rest_pixels = 0;
  const int step = params_.background_step;
  for (int y = step / 2; y < bgr.rows; y += step) {
    const uint8_t* e = exclude_.ptr<uint8_t>(y);
    const uint8_t* in = bgr.ptr<uint8_t>(y);
    for (int x = step / 2; x < bgr.cols; x += step) {
      if (e[x]) continue;
      rest_[bin(in + 3 * x)] += 1;
      ++rest_pixels;
    }
  }
  const float a = learned_ ? static_cast<float>(params_.rate) : 1.0f;
  const float hand_scale = a / core_pixels;
  const float rest_scale = rest_pixels > 0 ? a / rest_pixels : 0.0f;
  for (int i = 0; i < kBins * kBins; ++i) {
    hand_[i] = (1 - a) * hand_[i] + hand_scale * counts_[i];
    background_[i] = (1 - a) * background_[i] + rest_scale * rest_[i];
  }
  learned_ = true;
  idle_frames_ = 0;
  BuildTable();
  return true;
}

void HandColour::BuildTable() {
  // The hand's shares over 3x3 bins (a chrominance next to the hand's is the hand's too:
  // noise, a little more light), the background's per bin: a bin the background fills
  // more than the hand does stays background, however near the hand's colour it lies.
  const auto smoothed = [](const Histogram& h, int cb, int cr) {
    float sum = 0;
    for (int i = std::max(0, cb - 1); i <= std::min(kBins - 1, cb + 1); ++i)
      for (int j = std::max(0, cr - 1); j <= std::min(kBins - 1, cr + 1); ++j) sum += h[i * kBins + j];
    return sum / 9;
  };
  const float ratio = static_cast<float>(params_.min_ratio);
  const float least = static_cast<float>(params_.min_share);
  for (int cb = 0; cb < 256; ++cb) {
    uint8_t* row = table_.ptr<uint8_t>(cb);
    const bool cb_in = cb >= bounds_[0] && cb <= bounds_[1];
    for (int cr = 0; cr < 256; cr += 1 << kShift) {
      bool skin = false;
      if (cb_in) {
        const float h = smoothed(hand_, cb >> kShift, cr >> kShift);
        skin = h >= least && h >= ratio * background_[(cb >> kShift) * kBins + (cr >> kShift)];
      }
      for (int k = 0; k < 1 << kShift; ++k)
        row[cr + k] = skin && cr + k >= bounds_[2] && cr + k <= bounds_[3] ? 255 : 0;
    }
  }
}

}  // namespace handar
