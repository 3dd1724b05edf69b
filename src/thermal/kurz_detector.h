// The single-image touch detector of Kurz (000, section 4.2), as the baseline: t_min and
// t_max are the lowest and highest temperatures present in at least 5 pixels (object
// and hand); OpenCV's SimpleBlobDetector looks for bright circular blobs binarised
// between t1 = 15/16 t_min + 1/16 t_max and t2 = 5/8 t_min + 3/8 t_max, with a
// physical area of 0.32-1.54 cm^2 (converted to pixels through the surface scale);
// blobs whose centre is nearer than 10 px to the border are dropped, and so is every
// blob of a frame that has more than one. Temperatures are discretised to a byte over
// 25 degrees C first, as in the paper's implementation (3.1).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/params.h"
#include "thermal/touch_detector.h"

namespace handar {

struct ThermalBlob {
  cv::Point2f center;  // thermal image px
  float radius_px = 0;
  float contrast_c = 0;  // peak minus surface temperature; negative for a cold print
};

struct KurzDetectorParams {
  int extreme_pixels = 5;         // t_min / t_max: present in at least this many pixels
  double t1_fraction = 1.0 / 16;  // t1 = (1 - f1) t_min + f1 t_max
  double t2_fraction = 3.0 / 8;   // t2 = (1 - f2) t_min + f2 t_max
  double min_area_cm2 = 0.32;
  double max_area_cm2 = 1.54;
  int border_px = 10;
  bool single_blob = true;
  double span_c = 25;       // 8-bit discretisation span
  int threshold_steps = 8;  // binarisations between t1 and t2
  // "Circular blobs": the paper gives no value. A digital disc of 3 px radius (a
  // fingerprint at ~2 mm/px) has a contour circularity of 0.67, so OpenCV's usual 0.8
  // would reject every print at the paper's scale.
  double min_circularity = 0.6;
  int min_repeatability = 2;  // SimpleBlobDetector default

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("extreme_pixels", self.extreme_pixels, IntRange{1, 1000},
      "t_min and t_max are present in at least this many pixels");
    v("t1_fraction", self.t1_fraction, RealRange{0, 1}, "lower binarisation threshold");
    v("t2_fraction", self.t2_fraction, RealRange{0, 1}, "upper binarisation threshold");
    v("min_area_cm2", self.min_area_cm2, RealRange{0.01, 100}, "smallest print area");
    v("max_area_cm2", self.max_area_cm2, RealRange{0.01, 100}, "largest print area");
    v("border_px", self.border_px, IntRange{0, 1000}, "blobs nearer the border are dropped");
    v("single_blob", self.single_blob, "reject every blob of a frame with more than one");
    v("span_c", self.span_c, RealRange{1, 200}, "temperature span of the 8-bit discretisation");
    v("threshold_steps", self.threshold_steps, IntRange{1, 64}, "binarisations from t1 to t2");
    v("min_circularity", self.min_circularity, RealRange{0, 1}, "blob circularity filter");
    v("min_repeatability", self.min_repeatability, IntRange{1, 64},
      "thresholds a blob must appear at");
  }
  void CheckConsistency(const std::string& section) const;
};

class KurzDetector {
 public:
  KurzDetector(const KurzDetectorParams& params, double mm_per_px);
  // frame: CV_16UC1 centikelvin. Blobs found in this frame (at most one with single_blob).
  void Detect(const cv::Mat& frame, std::vector<ThermalBlob>* blobs);

 private:
  KurzDetectorParams params_;
  double mm_per_px_;
  cv::Mat bytes_;
  std::vector<int> histogram_;
  std::vector<cv::KeyPoint> keypoints_;
};

// The paper evaluates single frames; for one event per physical touch the baseline's
// per-frame blobs are grouped: a blob is a new touch unless one was seen within
// `radius_px` of it less than `gap_s` before.
class BlobEventGrouper {
 public:
  BlobEventGrouper(double radius_px = 5, double gap_s = 0.3)
      : radius_px_(radius_px), gap_s_(gap_s) {}
  void Process(const std::vector<ThermalBlob>& blobs, double t, int64_t frame, double mm_per_px,
               std::vector<TouchEvent>* events);

 private:
  struct Seen {
    cv::Point2f px;
    double t;
  };
  double radius_px_, gap_s_;
  std::vector<Seen> seen_;
};

}  // namespace handar
