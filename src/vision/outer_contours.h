// Outer contours of the regions of a binary mask by border following (Suzuki and Abe
// 1985), the same points in the same order as cv::findContours(mask, RETR_EXTERNAL,
// CHAIN_APPROX_NONE): the scan, the start pixel, the turn order and the marks that tell
// an outer border from one nested inside another region are those of OpenCV's
// implementation, so the result is identical (tests/vision/outer_contours_test.cc). Unlike
// cv::findContours, which copies the image, builds its contours in a CvMemStorage and then
// copies them into fresh vectors on every call, the padded mark image and the point
// vectors are kept between calls: tracing a mask of a size seen before allocates nothing
// once the vectors have grown to the contours' lengths.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace handar {

class OuterContours {
 public:
  // mask: CV_8UC1, any non-zero pixel is foreground. Afterwards contour(i), i < count(), is
  // the i-th contour findContours would return.
  void Trace(const cv::Mat& mask);

  int count() const { return count_; }
  const std::vector<cv::Point>& contour(int i) const { return contours_[i]; }
  std::vector<cv::Point>& contour(int i) { return contours_[i]; }

 private:
  void Follow(int x, int y, std::vector<cv::Point>* points);

  cv::Mat marks_;  // CV_8SC1, the mask with a zero border of one pixel: 0, 1 and the marks
  std::vector<std::vector<cv::Point>> contours_;  // grows, never shrinks: the kept buffers
  int count_ = 0;
};

}  // namespace handar
