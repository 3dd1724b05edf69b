#include "vision/upsample.h"

#include <algorithm>
#include <cmath>

namespace handar {
namespace {

// The source sample left of (or at) the centre of output pixel `i`, enlarged `factor` times
// from `size` source pixels, and the weight of the next sample; both clamped at the edges.
void Tap(int i, int factor, int size, int* left, float* weight) {
  const double at = (i + 0.5) / factor - 0.5;
  int l = static_cast<int>(std::floor(at));
  double w = at - l;
  if (l < 0) l = 0, w = 0;
  if (l >= size - 1) l = size - 1, w = 0;
  *left = l;
  *weight = static_cast<float>(w);
}

}  // namespace

void LinearUpsampler::Process(const cv::Mat& src, int factor, cv::Mat* dst) {
  CV_Assert(src.type() == CV_8UC3 && !src.empty() && factor >= 1);
  const int w = src.cols, h = src.rows, out_w = w * factor, out_h = h * factor;
  dst->create(out_h, out_w, CV_8UC3);
  left_.resize(out_w);
  weight_.resize(out_w);
  for (int x = 0; x < out_w; ++x) Tap(x, factor, w, &left_[x], &weight_[x]);
  // Along x, every source row once.
  rows_.resize(static_cast<size_t>(h) * out_w * 3);
  for (int y = 0; y < h; ++y) {
    const uint8_t* in = src.ptr<uint8_t>(y);
    float* out = rows_.data() + static_cast<size_t>(y) * out_w * 3;
    for (int x = 0; x < out_w; ++x) {
      const uint8_t* a = in + 3 * left_[x];
      const uint8_t* b = in + 3 * std::min(left_[x] + 1, w - 1);
      const float t = weight_[x];
      for (int c = 0; c < 3; ++c) out[3 * x + c] = a[c] + t * (b[c] - a[c]);
    }
  }
  // Along y, between two of those rows.
  for (int y = 0; y < out_h; ++y) {
    int top;
    float t;
    Tap(y, factor, h, &top, &t);
    const float* a = rows_.data() + static_cast<size_t>(top) * out_w * 3;
    const float* b = rows_.data() + static_cast<size_t>(std::min(top + 1, h - 1)) * out_w * 3;
    uint8_t* out = dst->ptr<uint8_t>(y);
    for (int i = 0; i < out_w * 3; ++i)
      out[i] = static_cast<uint8_t>(std::clamp(std::lround(a[i] + t * (b[i] - a[i])), 0L, 255L));
  }
}

}  // namespace handar
