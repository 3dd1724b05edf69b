// The gesture image of a hand (004 section 4.1): its segmented region normalised to
// 80x80. Beyond the paper, position and scale are normalised too (the window is centred
// above the palm, sized by the palm radius), the in-plane rotation optionally (wrist
// down), and a disc at every extended fingertip (Hand::gesture_fingertips) weighs up the
// fingers, which tell the gestures apart while the palm dominates the bare silhouette.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/types.h"

namespace handar {

struct HandTemplateParams {
  int size = 80;               // side of the normalised image (paper: 80)
  double window_radii = 6.0;   // window side, in palm radii
  double window_shift = 1.3;   // window centre above the palm centre, in palm radii
  double blur_sigma = 1.0;     // smoothing of the normalised mask, output pixels
  bool align_rotation = true;  // turn the hand so the wrist points down
  bool grey_levels = false;    // the hand's luminance inside the mask, not the mask alone
  double tip_weight = 0.5;     // weight of the fingertip marks added to the silhouette
  double tip_radius = 1.0;     // fingertip mark radius, palm radii

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("size", self.size, IntRange{16, 256}, "side of the normalised hand image, px");
    v("window_radii", self.window_radii, RealRange{1, 20}, "window side, palm radii");
    v("window_shift", self.window_shift, RealRange{-5, 5},
      "window centre above the palm centre, palm radii");
    v("blur_sigma", self.blur_sigma, RealRange{0, 10}, "smoothing of the normalised image, px");
    v("align_rotation", self.align_rotation, "turn each hand so its wrist points down");
    v("grey_levels", self.grey_levels, "use the hand's grey levels inside its mask");
    v("tip_weight", self.tip_weight, RealRange{0, 10},
      "weight of a mark at each extended fingertip, relative to the silhouette");
    v("tip_radius", self.tip_radius, RealRange{0.05, 2}, "fingertip mark radius, palm radii");
  }
};

class HandNormalizer {
 public:
  explicit HandNormalizer(const HandTemplateParams& params);

  // The normalised image (CV_32F, size x size, 0..1) of `hand` found in `bgr`.
  void Process(const Hand& hand, const cv::Mat& bgr, cv::Mat* normalized);

  // The hand's area over its outline's convex hull, 0..1 (-1 for no outline): high for a
  // compact shape such as the closed O, lower for a fist with the thumb held out.
  double Solidity(const Hand& hand);

  const HandTemplateParams& params() const { return params_; }

 private:
  HandTemplateParams params_;
  std::vector<cv::Point> outline_, sorted_, hull_;
  std::vector<cv::Point2d> crossings_;  // FillPolygon's buffer
  cv::Mat mask_, grey_, warped_, tips_;
  cv::Mat blur_kernel_, blur_rows_;  // the Gaussian's taps; the image blurred along x
};

// The zero-mean, unit-norm form of an image, as one row: Pearson's r of eq. 8 between
// two images is then the dot product of their forms. Returns false for a flat image.
bool PearsonForm(const cv::Mat& image, cv::Mat* form);

// Sets to 255 the pixels of `mask` (CV_8UC1) that the closed polygon `outline` covers
// (coordinates with `shift` fractional bits, as cv::fillPoly takes them): on each row the
// pixels between pairs of edge crossings (even-odd rule) and the pixels of the outline as
// 8-connected lines, vertex rows rounded to whole pixels. It differs from cv::fillPoly on
// about 0.1 % of the pixels of hand-like shapes, all on the boundary (tests/gesture).
// `crossings` is a buffer kept between calls (cv::fillPoly allocates its edges every call).
void FillPolygon(const std::vector<cv::Point>& outline, int shift, cv::Mat* mask,
                 std::vector<cv::Point2d>* crossings);

// Area of the convex hull of `points` (Andrew's monotone chain), with buffers kept between
// calls (cv::convexHull allocates on every call); 0 for fewer than three points.
double ConvexHullArea(const std::vector<cv::Point>& points, std::vector<cv::Point>* sorted,
                      std::vector<cv::Point>* hull);

// Gaussian smoothing of a CV_32F image in place, as cv::GaussianBlur with `kernel`
// (cv::getGaussianKernel, CV_32F) along both axes and BORDER_REFLECT_101, into buffers
// that are kept (cv::GaussianBlur builds its filter anew on every call).
void SeparableBlur(const cv::Mat& kernel, cv::Mat* image, cv::Mat* rows_buffer);

}  // namespace handar
