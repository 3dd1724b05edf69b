// Connected regions of a temperature-contrast image (temperature minus the surface's):
// warm regions above +threshold and cold ones below -threshold, 8-connected, with the
// statistics the touch detector needs. Buffers are kept between frames, so labelling a
// frame of the same size allocates nothing.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace handar {

struct ContrastComponent {
  int label = 0;   // value in labels(); warm and cold components share one numbering
  int sign = 1;    // +1 warm, -1 cold
  int area = 0;    // pixels beyond the threshold
  float peak = 0;  // largest |contrast|, K
  cv::Rect bbox;
};

// The centre, spread and size of one component measured on its pixels beyond half its
// peak (a print's plateau, whatever the contrast).
struct ComponentShape {
  cv::Point2f centroid;  // contrast-weighted, sub-pixel
  int half_peak_area = 0;
  double inertia_ratio = 0;  // smaller over larger second moment, 1 for a disc
};

class ContrastComponents {
 public:
  // contrast: CV_32F. Replaces `components`.
  void Label(const cv::Mat& contrast, float threshold, std::vector<ContrastComponent>* components);
  const cv::Mat& labels() const { return labels_; }  // CV_32S, 0 = none
  ComponentShape Shape(const cv::Mat& contrast, const ContrastComponent& component) const;

 private:
  cv::Mat labels_;
  std::vector<int> stack_;
};

}  // namespace handar
