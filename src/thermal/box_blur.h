// The 3x3 mean of a CV_32F image with replicated borders: the same values, to the bit, as
// cv::blur(src, dst, {3, 3}, {-1, -1}, BORDER_REPLICATE) on images whose pixels span at
// most 2^29 in magnitude between their smallest non-zero and largest, where sums of nine
// floats in double are exact (temperature contrasts in K are; tests/thermal/
// box_blur_test.cc). OpenCV builds a filter engine with its row buffers on every call;
// here the row sums are kept, so nothing is allocated for a size seen before.
#pragma once

#include <opencv2/core.hpp>

namespace handar {

class BoxBlur3 {
 public:
  // src, dst: CV_32FC1 of one size, not the same image.
  void Apply(const cv::Mat& src, cv::Mat* dst);

 private:
  cv::Mat row_sums_;  // CV_64FC1
};

}  // namespace handar
