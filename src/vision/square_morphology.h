// Erosion and dilation of an 8-bit mask by a (2r+1)x(2r+1) square, as a running minimum
// (maximum) along rows and then along columns: the same result as cv::erode / cv::dilate
// with a MORPH_RECT kernel and OpenCV's default border (pixels outside the image do not
// take part), without the per-call filter engines, stripes and temporaries OpenCV
// allocates. `buffer` holds the pass along rows: nothing is allocated once it has the
// image's size.
#pragma once

#include <opencv2/core.hpp>

namespace handar {

// In place on a CV_8UC1 image; radius 0 leaves it unchanged.
void SquareErode(int radius, cv::Mat* image, cv::Mat* buffer);
void SquareDilate(int radius, cv::Mat* image, cv::Mat* buffer);

// Opening (erode, then dilate) and closing (dilate, then erode), as cv::morphologyEx.
inline void SquareOpen(int radius, cv::Mat* image, cv::Mat* buffer) {
  SquareErode(radius, image, buffer);
  SquareDilate(radius, image, buffer);
}
inline void SquareClose(int radius, cv::Mat* image, cv::Mat* buffer) {
  SquareDilate(radius, image, buffer);
  SquareErode(radius, image, buffer);
}

}  // namespace handar
