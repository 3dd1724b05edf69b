// Fingertips by l-curvature along the hand contour (eq. 4 of 004): at contour point
// p_i the cosine of the angle between p_i→p_{i-l} and p_i→p_{i+l}; sharp convex points
// (peaks, told from valleys by the turn direction) far enough from the palm centre are
// candidates. The step l scales with the palm radius, so a 100x100 photo and a 720p
// frame behave alike. Candidates are reduced to one per run along the contour
// (non-maximum suppression), points on the image border (a cut arm), peaks whose extreme
// lies in the border band (a finger the frame cuts: Hand::cut_fingers) and points toward
// the wrist are rejected (Katz 5.1), near ones merged, and each tip is refined to
// sub-pixel as the extreme contour point along the finger axis. A peak as wide as
// several fingers (fingers held together) is split by its width. A tip near the palm
// must stand free: a curled finger (the closed O seen from the side) makes a short,
// thick bump beyond the palm circle, an extended one a finger-wide stalk.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/types.h"

namespace handar {

struct FingertipParams {
  double l_fraction = 0.85;             // l, in contour points, per pixel of palm radius
  double wide_scale = 1.7;              // the second, longer l, as a multiple of the first
  double max_angle_deg = 65;            // peak when the angle at p_i is below this
  double min_tip_distance = 1.45;       // tip to palm centre, in palm radii
  double wrist_exclusion_deg = 75;      // no finger points within this angle of the wrist
  double border_margin = 3;             // px at 480 lines: tips this near the border are cut arms
  double merge_distance = 0.3;          // tips nearer than this (palm radii) are one
  double finger_width = 0.38;           // expected width of one finger, in palm radii
  bool split_touching = true;           // split a peak as wide as several fingers
  double split_ratio = 1.6;             // a peak this many finger widths wide is split
  double neighbour_jump = 0.5;          // a side step this many finger widths is a fused finger
  double neighbour_max_depth = 1.4;     // ... when at most this far below the tip, palm radii
  double neighbour_min_distance = 2.6;  // ... and this far from the palm centre, palm radii
  double free_distance = 2.0;           // tips nearer than this (palm radii) must stand free:
  double min_free_length = 0.6;         // ... one finger wide this far below the tip, palm radii
  // Not a config field: the gesture hand's detector (vision/hand_features) keeps a finger
  // the border cuts as a tip where it leaves the frame, since a gesture counts fingers;
  // the marker's drops it, since its pose needs true tips.
  bool keep_cut_fingers = false;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("l_fraction", self.l_fraction, RealRange{0.1, 3}, "l-curvature step per palm radius");
    v("wide_scale", self.wide_scale, RealRange{1, 4}, "second l-curvature step, times l");
    v("max_angle_deg", self.max_angle_deg, RealRange{5, 120}, "sharpest angle that is a peak");
    v("min_tip_distance", self.min_tip_distance, RealRange{0, 5},
      "least tip distance from the palm centre, palm radii");
    v("wrist_exclusion_deg", self.wrist_exclusion_deg, RealRange{0, 180},
      "cone around the wrist direction without fingers");
    v("border_margin", self.border_margin, RealRange{0, 100}, "border band without tips, px");
    v("merge_distance", self.merge_distance, RealRange{0, 5}, "merge radius, palm radii");
    v("finger_width", self.finger_width, RealRange{0.05, 2}, "one finger's width, palm radii");
    v("split_touching", self.split_touching, "split peaks as wide as several fingers");
    v("split_ratio", self.split_ratio, RealRange{1, 5}, "peak width that is split, fingers");
    v("neighbour_jump", self.neighbour_jump, RealRange{0.1, 5},
      "side step along a finger that is a fused neighbour, finger widths");
    v("neighbour_max_depth", self.neighbour_max_depth, RealRange{0, 5},
      "deepest such step below the tip, palm radii");
    v("neighbour_min_distance", self.neighbour_min_distance, RealRange{0, 10},
      "least distance of a fused neighbour's tip from the palm centre, palm radii");
    v("free_distance", self.free_distance, RealRange{0, 10},
      "tips nearer the palm centre than this (palm radii) must stand free as one finger");
    v("min_free_length", self.min_free_length, RealRange{0, 5},
      "length below such a tip that is at most split_ratio finger widths wide, palm radii");
  }
};

class FingertipDetector {
 public:
  explicit FingertipDetector(const FingertipParams& params);

  // Fills `tips` (unordered) from hand.contour, palm and wrist.
  // `region` is the filled hand region in bbox coordinates with a 1 px margin
  // (HandExtractor::region), used to measure finger widths.
  void Process(const cv::Mat& region, const cv::Size& frame, const Hand& hand,
               std::vector<Fingertip>* tips);

  // The l-curvature cosine of the last hand, one per contour point (for overlays/tests).
  const std::vector<float>& curvature() const { return curvature_; }
  // The widest angle from the wrist direction (degrees) of a contour point of the last
  // hand that the wrist cone alone kept from being a candidate, 0 when there was none: a
  // narrower cone finds the same tips unless it is narrower than this.
  float widest_hidden_deg() const { return widest_hidden_; }
  // Fingers of the last hand that the image border cuts: the extreme of the outline along
  // the finger lies in the border band, so what shows is where the finger leaves the
  // frame, not its tip. They are not among the tips.
  int cut_fingers() const { return cut_fingers_; }
  // Where cut finger i (< cut_fingers()) meets the border.
  cv::Point2f cut_finger_end(int i) const { return cut_ends_[i]; }

 private:
  // The border band without tips (border_margin, scaled to the frame's height), px.
  float BorderMargin(const cv::Size& frame) const;
  void FindPeaks(const cv::Size& frame, const Hand& hand, int step);
  Fingertip Refine(const Hand& hand, int index, int step) const;
  cv::Point2f PreciseTip(const cv::Mat& region, const Hand& hand, const Fingertip& tip) const;
  bool Inside(const cv::Mat& region, const Hand& hand, cv::Point2f p) const;
  float Extent(const cv::Mat& region, const Hand& hand, cv::Point2f from, cv::Point2f direction,
               float limit, float step) const;
  float MeasureWidth(const cv::Mat& region, const Hand& hand, const Fingertip& tip) const;
  void SplitTouching(const Hand& hand, int step);
  void FindFusedNeighbours(const cv::Mat& region, const Hand& hand, int step);
  void Merge(const Hand& hand);
  bool StandsFree(const cv::Mat& region, const Hand& hand, const Fingertip& tip) const;
  void DropCurled(const cv::Mat& region, const Hand& hand);

  FingertipParams params_;
  std::vector<float> curvature_;
  std::vector<int> peaks_;
  std::vector<uint8_t> candidate_;
  std::vector<Fingertip> scratch_;
  std::vector<float> profile_;
  std::vector<Fingertip> tips_;
  std::vector<cv::Point2f> cut_;  // where the cut fingers leave the frame
  float widest_hidden_ = 0;
  int cut_fingers_ = 0;
  std::array<cv::Point2f, 5> cut_ends_{};
};

}  // namespace handar
