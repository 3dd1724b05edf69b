#include "vision/square_morphology.h"

#include <algorithm>
#include <cstring>

namespace handar {
namespace {

template <bool kErode>
inline uint8_t Extreme(uint8_t a, uint8_t b) {
  return kErode ? std::min(a, b) : std::max(a, b);
}

// dst[x] = extreme of src[x-r .. x+r] clipped to the row: one contiguous pass per offset,
// which the compiler vectorises.
template <bool kErode>
void AlongRow(const uint8_t* src, int cols, int radius, uint8_t* dst) {
  std::memcpy(dst, src, static_cast<size_t>(cols));
  for (int k = 1; k <= radius && k < cols; ++k) {
    for (int x = 0; x < cols - k; ++x) dst[x] = Extreme<kErode>(dst[x], src[x + k]);
    for (int x = k; x < cols; ++x) dst[x] = Extreme<kErode>(dst[x], src[x - k]);
  }
}

template <bool kErode>
void Apply(int radius, cv::Mat* image, cv::Mat* buffer) {
  CV_Assert(image->type() == CV_8UC1);
  if (radius <= 0 || image->empty()) return;
  const int rows = image->rows, cols = image->cols;
  buffer->create(rows, cols, CV_8UC1);
  for (int y = 0; y < rows; ++y)
    AlongRow<kErode>(image->ptr<uint8_t>(y), cols, radius, buffer->ptr<uint8_t>(y));
  // Along columns: the window is clipped to the rows of the image.
  for (int y = 0; y < rows; ++y) {
    uint8_t* dst = image->ptr<uint8_t>(y);
    const int first = std::max(0, y - radius), last = std::min(rows - 1, y + radius);
    std::memcpy(dst, buffer->ptr<uint8_t>(first), static_cast<size_t>(cols));
    for (int r = first + 1; r <= last; ++r) {
      const uint8_t* src = buffer->ptr<uint8_t>(r);
      for (int x = 0; x < cols; ++x) dst[x] = Extreme<kErode>(dst[x], src[x]);
    }
  }
}

}  // namespace

void SquareErode(int radius, cv::Mat* image, cv::Mat* buffer) {
  Apply<true>(radius, image, buffer);
}

void SquareDilate(int radius, cv::Mat* image, cv::Mat* buffer) {
  Apply<false>(radius, image, buffer);
}

}  // namespace handar
