// Warm prints on an object in one thermal image: regions warmer than the object's own
// temperature (the median over the object's pixels), each with its centre and radius
// (002, "the simple blob detection algorithm ... detects the regions that differ in
// temperature from the ambient temperature, and outputs the center point coordinates u
// and v, and radius r of each region"). Built on the touch detector's contrast
// components; unlike Kurz 4.2 any number of prints is kept (a grasp leaves several).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/params.h"
#include "thermal/box_blur.h"
#include "thermal/contrast_components.h"

namespace handar {

struct WarmRegionParams {
  // Above the object's temperature that makes a region, K: seven times the noise of a 3x3
  // mean of 8-bit frames over 25 K with NETD 0.05 K (about 0.02 K).
  double min_contrast_c = 0.15;
  double min_peak_c = 0.3;          // a region whose 3x3 mean never reaches this is noise, K
  int min_area_px = 5;              // pixels at half the peak
  double min_inertia_ratio = 0.15;  // smaller over larger second moment (seen obliquely, a
                                    // disc is an ellipse)
  int object_erode_px = 2;          // the object's rim is left out of its median temperature

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("min_contrast_c", self.min_contrast_c, RealRange{0.01, 50},
      "contrast above the object's temperature that makes a region, K");
    v("min_peak_c", self.min_peak_c, RealRange{0.01, 50}, "least peak contrast of a print, K");
    v("min_area_px", self.min_area_px, IntRange{1, 100000}, "least print area at half peak");
    v("min_inertia_ratio", self.min_inertia_ratio, RealRange{0, 1}, "roundness of a print");
    v("object_erode_px", self.object_erode_px, IntRange{0, 50},
      "object rim left out of its temperature");
  }
};

struct WarmRegion {
  cv::Point2d center;    // contrast-weighted centroid at half peak, image pixels
  double radius_px = 0;  // of the disc with the half-peak area
  int area_px = 0;
  double peak_c = 0;  // contrast, K
};

class WarmRegionDetector {
 public:
  explicit WarmRegionDetector(const WarmRegionParams& params);

  // celsius: CV_32F; object_mask: CV_8U, non-zero where the object is seen. Replaces
  // `regions`. `object_c` receives the object's temperature.
  void Process(const cv::Mat& celsius, const cv::Mat& object_mask, std::vector<WarmRegion>* regions,
               double* object_c = nullptr);

 private:
  WarmRegionParams params_;
  ContrastComponents components_;
  std::vector<ContrastComponent> found_;
  std::vector<float> samples_;
  cv::Mat core_, contrast_, smoothed_;
  BoxBlur3 blur_;
};

}  // namespace handar
