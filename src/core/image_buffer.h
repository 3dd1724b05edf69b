// Per-frame images without per-frame allocation: a view of the needed size into storage
// that only grows, and clearing without cv::Mat::setTo (which allocates for its scalar).
#pragma once

#include <algorithm>
#include <cstring>
#include <opencv2/core.hpp>

namespace handar {

// A rows x cols view of *storage; the storage is reallocated (larger) only when too small.
inline cv::Mat GrowView(cv::Mat* storage, int rows, int cols, int type) {
  if (storage->rows < rows || storage->cols < cols || storage->type() != type)
    storage->create(std::max(rows, storage->rows), std::max(cols, storage->cols), type);
  return (*storage)(cv::Rect(0, 0, cols, rows));
}

// Every byte of the image (or view) to zero.
inline void SetZero(cv::Mat* image) {
  const size_t bytes = image->cols * image->elemSize();
  for (int y = 0; y < image->rows; ++y) std::memset(image->ptr(y), 0, bytes);
}

}  // namespace handar
