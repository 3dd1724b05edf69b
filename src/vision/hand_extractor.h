// Hand regions from a skin mask: connected regions by their outer contours, the two
// largest above a minimum area kept as hands, each with its palm centre at the maximum
// of the distance transform (eq. 3 of 004) and the palm radius, the value there. The
// wrist direction comes from where the arm leaves the image, or else from the shape.
// Per frame nothing is allocated once the buffers have grown (contours by
// vision/outer_contours, distances by vision/chamfer_distance, the regions in images of
// the frame's size): the hands' contour and fingertip vectors stay with the extractor
// while a hand is away, so a hand that comes and goes costs no allocation either.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/types.h"
#include "vision/chamfer_distance.h"
#include "vision/outer_contours.h"

namespace handar {

struct HandExtractorParams {
  int max_hands = 2;
  double min_area_fraction = 0.004;  // of the frame area
  double border_margin = 2;          // px: contour points this near the border touch it
  int distance_max_side = 128;       // the distance transform runs on at most this size

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("max_hands", self.max_hands, IntRange{0, 2}, "hands kept per frame, largest first");
    v("min_area_fraction", self.min_area_fraction, RealRange{0, 1},
      "smallest hand, as a fraction of the frame area");
    v("border_margin", self.border_margin, RealRange{0, 50},
      "px from the image border that count as touching it");
    v("distance_max_side", self.distance_max_side, IntRange{16, 4096},
      "longest side of the (shrunk) region the distance transform runs on, px");
  }
};

class HandExtractor {
 public:
  explicit HandExtractor(const HandExtractorParams& params);

  // mask: CV_8UC1 skin mask. hands: cleared, then filled largest first; each with
  // contour, bbox, area, palm centre and radius, wrist direction.
  void Process(const cv::Mat& mask, std::vector<Hand>* hands);

  // The filled hand region of the last Process() call for hand `index`, in the
  // coordinates of its bbox with a 1 px margin.
  const cv::Mat& region(int index) const { return buffers_[index].region; }
  // The distance transform of that region (shrunk by distance_shrink(index), with a
  // 1 px margin of its own), for tests.
  const cv::Mat& distance(int index) const { return buffers_[index].distance; }
  int distance_shrink(int index) const { return buffers_[index].shrink; }
  // The hand's confident core in the same coordinates: points deeper inside than
  // `fraction` palm radii (from the distance transform). `core` is a view of a buffer
  // of the extractor, valid until the next call.
  void CoreMask(int index, double fraction, float palm_radius, cv::Mat* core);

 private:
  struct Buffers {
    cv::Mat region_storage, small_storage, distance_storage, core_storage;  // frame-sized
    cv::Mat region, small_region, distance;  // views of the storage
    int shrink = 1;
  };
  void FillRegion(const std::vector<cv::Point>& contour, const cv::Rect& box, Buffers* b);
  void FindPalm(int index, Hand* hand);
  void FindWrist(const cv::Size& frame, Hand* hand) const;

  HandExtractorParams params_;
  OuterContours contours_;
  ChamferDistance chamfer_;
  std::vector<std::pair<double, int>> by_area_;
  std::vector<Buffers> buffers_;
  std::vector<Hand> spare_;  // the buffers of hands not in the last frame
  std::vector<int> flood_;   // pixel stack of the region fill
};

}  // namespace handar
