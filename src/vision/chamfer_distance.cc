#include "vision/chamfer_distance.h"

#include <algorithm>
#include <climits>
#include <cstdint>

#include "core/image_buffer.h"

namespace handar {
namespace {

constexpr int kBorder = 2;
constexpr int kShift = 16;
// The mask's steps in 16.16 fixed point, rounded as OpenCV rounds them (adding 0.5 and
// truncating: to nearest for these positive constants; lround is not constexpr).
constexpr uint32_t Fixed(double v) {
  return static_cast<uint32_t>(v * (1 << kShift) + 0.5);  // NOLINT(bugprone-incorrect-roundings)
}
constexpr uint32_t kAxial = Fixed(1.0), kDiagonal = Fixed(1.4f), kKnight = Fixed(2.1969f);
// Outside the image, and the distance of a pixel no background can be reached from.
constexpr uint32_t kFar = INT_MAX >> 2;

}  // namespace

void ChamferDistance::Compute(const cv::Mat& src, cv::Mat* distance) {
  CV_Assert(src.type() == CV_8UC1);
  const int rows = src.rows, cols = src.cols;
  // A view of storage that only grows: regions change size from frame to frame.
  cv::Mat work = GrowView(&work_, rows + 2 * kBorder, cols + 2 * kBorder, CV_32SC1);
  distance->create(rows, cols, CV_32FC1);
  const ptrdiff_t step = static_cast<ptrdiff_t>(work.step1());
  for (int y = 0; y < kBorder; ++y) {
    std::fill_n(work.ptr<uint32_t>(y), work.cols, kFar);
    std::fill_n(work.ptr<uint32_t>(rows + kBorder + y), work.cols, kFar);
  }
  // Forward pass: neighbours above and to the left.
  for (int y = 0; y < rows; ++y) {
    const uint8_t* s = src.ptr<uint8_t>(y);
    uint32_t* t = work.ptr<uint32_t>(y + kBorder) + kBorder;
    for (int j = 0; j < kBorder; ++j) t[-j - 1] = t[cols + j] = kFar;
    for (int x = 0; x < cols; ++x) {
      if (!s[x]) {
        t[x] = 0;
        continue;
      }
      const uint32_t* up2 = t + x - 2 * step;
      const uint32_t* up1 = t + x - step;
      uint32_t d = std::min({kFar, up2[-1] + kKnight, up2[1] + kKnight});
      d = std::min(d, up1[-2] + kKnight);
      d = std::min(d, up1[-1] + kDiagonal);
      d = std::min(d, up1[0] + kAxial);
      d = std::min(d, up1[1] + kDiagonal);
      d = std::min(d, up1[2] + kKnight);
      d = std::min(d, t[x - 1] + kAxial);
      t[x] = d;
    }
  }
  // Backward pass: neighbours below and to the right, then the value in pixels.
  constexpr float kScale = 1.0f / (1 << kShift);
  for (int y = rows - 1; y >= 0; --y) {
    float* out = distance->ptr<float>(y);
    uint32_t* t = work.ptr<uint32_t>(y + kBorder) + kBorder;
    for (int x = cols - 1; x >= 0; --x) {
      uint32_t d = t[x];
      if (d > kAxial) {
        const uint32_t* down2 = t + x + 2 * step;
        const uint32_t* down1 = t + x + step;
        d = std::min(d, down2[1] + kKnight);
        d = std::min(d, down2[-1] + kKnight);
        d = std::min(d, down1[2] + kKnight);
        d = std::min(d, down1[1] + kDiagonal);
        d = std::min(d, down1[0] + kAxial);
        d = std::min(d, down1[-1] + kDiagonal);
        d = std::min(d, down1[-2] + kKnight);
        d = std::min(d, t[x + 1] + kAxial);
        t[x] = d;
      }
      out[x] = static_cast<float>(d) * kScale;
    }
  }
}

}  // namespace handar
