// Distance to the nearest zero pixel by the 5x5 chamfer mask (Borgefors 1986: steps of 1,
// 1.4 and 2.1969 for the axial, diagonal and knight's moves), in two raster passes: the
// same values, to the bit, as cv::distanceTransform(src, dst, DIST_L2, DIST_MASK_5,
// CV_32F), which works the same way in 16.16 fixed point (tests/vision/
// chamfer_distance_test.cc). OpenCV allocates its padded work image on every call; here it
// is kept, so nothing is allocated once it has held an image of the size.
#pragma once

#include <opencv2/core.hpp>

namespace handar {

class ChamferDistance {
 public:
  // src: CV_8UC1 (zero = background). distance: CV_32FC1 of src's size (kept if it has it).
  void Compute(const cv::Mat& src, cv::Mat* distance);

 private:
  cv::Mat work_;  // CV_32SC1 storage: the image with two rows and columns of border
};

}  // namespace handar
