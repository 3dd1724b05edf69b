// Bilinear enlargement of a BGR image by a whole factor, as cv::resize(INTER_LINEAR) does it
// (pixel centres aligned, edges replicated), into buffers kept between calls: cv::resize
// allocates its work buffers on every call. Values agree with cv::resize to within one
// grey level (it rounds its fixed-point weights differently).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace handar {

class LinearUpsampler {
 public:
  // `dst` becomes `src` (CV_8UC3) enlarged `factor` (>= 1) times along both axes.
  void Process(const cv::Mat& src, int factor, cv::Mat* dst);

 private:
  std::vector<float> rows_;    // each source row interpolated along x
  std::vector<int> left_;      // per output column: its left source column
  std::vector<float> weight_;  // ... and the weight of the column right of it
};

}  // namespace handar
