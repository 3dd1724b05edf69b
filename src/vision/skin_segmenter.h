// Skin segmentation in YCbCr, eq. 1-2 of 004: a pixel is skin when its chrominance
// (Cb, Cr) lies in a box; luminance is ignored so brightness changes do not matter.
// The box printed in eq. 2 does not contain skin under eq. 1 with the usual +128
// offset (skin has Cb < 128), so the defaults were measured on the sign-digit photos
// (docs/hand-features.md, "Skin model"). Beyond the paper, an optional adaptive model learns the mean
// and spread of (Cb, Cr) over the confident core of the hand, updated slowly, and
// classifies with the box they give (kept inside the static box grown by a margin),
// so it follows changing light at the same cost per pixel. Also beyond the paper, pale
// skin: a hand whose chrominance presses against the box's lowest Cr (fair skin under
// white light, most on the lit side of the fingers) is grown into the few Cr levels
// below it, near the hand and connected to it only, so the box stays as tight as before
// for every other pixel of the frame. In frames with a pale hand, the lowest Cr falls by a
// few levels for bright pixels only (skin's chrominance moves toward white's as it nears
// full brightness): the frame is segmented again with that bound, per pixel, without the
// vector path.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/params.h"

namespace handar {

struct SkinParams {
  // Chrominance box with +128 offset (eq. 2 ranges, re-measured).
  int cb_min = 77;
  int cb_max = 127;
  int cr_min = 134;
  int cr_max = 173;
  // Morphological clean-up; radii in pixels for a 480-line frame, scaled to the frame.
  double open_radius = 1.5;
  double close_radius = 1.6;
  // Adaptive chrominance model (beyond the paper).
  bool adaptive = false;
  double adaptive_rate = 0.05;    // weight of the newest frame in the running model
  double adaptive_sigma = 2.5;    // half-width of the learned box, standard deviations
  double adaptive_margin = 12.0;  // the learned box stays in the static box grown by this
  int adaptive_min_pixels = 200;  // fewer core pixels than this: no update
  // Pale hands (beyond the paper).
  int pale_band = 2;            // Cr levels at the box's lower edge that tell a pale hand
  double pale_fraction = 0.08;  // of a hand's pixels in that band to count it pale
  int pale_extension = 0;       // Cr levels below cr_min a pale hand grows into; 0: off
  double pale_reach = 1.0;      // how far beyond its box it grows, palm radii
  double pale_min_luma = 1.0;   // below the box only as bright as this times the hand's mean
  double pale_near = 0.25;      // and this close to the hand's box pixels, palm radii
  // Bright skin (beyond the paper): where the luminance is at least bright_luma, Cr
  // down to cr_min - bright_extension is skin too (0: off). When bright_pale_fraction is
  // above 0, only in frames with a pale hand: the largest hand has at least that share of
  // its pixels bright and in the lowest pale_band Cr levels of the box.
  int bright_extension = 3;
  int bright_luma = 210;
  double bright_pale_fraction = 0.1;
  // Luminance edges (beyond the paper): when the largest skin region covers more than
  // edge_cut_area of the frame (a hand joined to a skin-coloured wall, face or table), skin
  // pixels on a Canny edge of the luminance, grown by edge_width px, are cut from the mask,
  // so the hand is its own region wherever its outline shows in the luminance; the hands
  // kept are closed by edge_close px and regain their outline (vision/hand_features). A
  // hand alone is left whole: the creases and touching fingers of a real hand are edges
  // too, so a cut whose largest hand keeps edge_undo_share of the region's area (it parted
  // no room) is undone, and after the cut only a region larger than edge_drop_area is the
  // room.
  double edge_cut_area = 0.15;            // 1: off
  double edge_low = 40, edge_high = 100;  // Canny hysteresis thresholds (L2 gradient)
  int edge_width = 1;
  double edge_drop_area = 0.35;   // still larger after the cut: the room, dropped
  int edge_close = 3;             // closing of the hands kept before they grow back, px
  double edge_undo_share = 0.4;   // a cut whose hand keeps this share of the region is undone
  // A region still larger than edge_drop_area after the cut is cut again, alone, with the
  // Canny thresholds times edge_recut_scale (0, the default: dropped at once), before it is
  // dropped (docs/vision.md, step 4, says what it gains and costs).
  double edge_recut_scale = 0;
  // In a sequence: a hand that looked whole (edge_memory_fingers fingers, no larger than
  // edge_drop_area) is known for edge_memory_frames frames; a region holding its palm that
  // grew past edge_memory_grow times its area is cut whatever its size, and the cut is
  // kept when the piece at its palm has at least edge_memory_keep of its area and either
  // more extended fingers than the region had (fewer than five) or the region was
  // edge_memory_joined times the hand's area; a region of five fingers and no more than
  // that area is not cut.
  int edge_memory_frames = 15;    // 0: off
  int edge_memory_fingers = 4;
  double edge_memory_grow = 1, edge_memory_keep = 0.6, edge_memory_joined = 1.2;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("cb_min", self.cb_min, IntRange{0, 255}, "lowest Cb of skin (eq. 2, +128 offset)");
    v("cb_max", self.cb_max, IntRange{0, 255}, "highest Cb of skin");
    v("cr_min", self.cr_min, IntRange{0, 255}, "lowest Cr of skin");
    v("cr_max", self.cr_max, IntRange{0, 255}, "highest Cr of skin");
    v("open_radius", self.open_radius, RealRange{0, 20}, "opening radius, px at 480 lines");
    v("close_radius", self.close_radius, RealRange{0, 20}, "closing radius, px at 480 lines");
    v("adaptive", self.adaptive, "learn the skin chrominance from the tracked hand");
    v("adaptive_rate", self.adaptive_rate, RealRange{0, 1}, "running-model update weight");
    v("adaptive_sigma", self.adaptive_sigma, RealRange{0.5, 10},
      "learned box half-width, standard deviations");
    v("adaptive_margin", self.adaptive_margin, RealRange{0, 128},
      "growth of the static box that bounds the learned one");
    v("adaptive_min_pixels", self.adaptive_min_pixels, IntRange{1, 1 << 30},
      "core pixels needed for an update");
    v("pale_band", self.pale_band, IntRange{1, 64},
      "Cr levels from cr_min up whose share tells a pale hand");
    v("pale_fraction", self.pale_fraction, RealRange{0, 1},
      "share of a hand's pixels in the pale band that makes it pale");
    v("pale_extension", self.pale_extension, IntRange{0, 64},
      "Cr levels below cr_min a pale hand grows into (0: off)");
    v("pale_reach", self.pale_reach, RealRange{0, 10},
      "how far beyond its bounding box a pale hand grows, palm radii");
    v("pale_min_luma", self.pale_min_luma, RealRange{0, 4},
      "luminance the pixels below the box need, times the hand's mean luminance");
    v("pale_near", self.pale_near, RealRange{0, 10},
      "how far from the hand's box pixels a pale hand grows, palm radii");
    v("bright_extension", self.bright_extension, IntRange{0, 64},
      "Cr levels below cr_min that are skin where the luminance is at least bright_luma (0: off)");
    v("bright_luma", self.bright_luma, IntRange{0, 255},
      "least luminance (Y) at which Cr below cr_min counts as skin");
    v("bright_pale_fraction", self.bright_pale_fraction, RealRange{0, 1},
      "share of the largest hand's pixels bright and in the pale band that turns the bright bound "
      "on (0: always on)");
    v("edge_cut_area", self.edge_cut_area, RealRange{0, 1},
      "share of the frame the largest skin region must exceed for the edge cut (1: off)");
    v("edge_low", self.edge_low, RealRange{0, 1000}, "Canny low threshold of the edge cut");
    v("edge_high", self.edge_high, RealRange{0, 1000}, "Canny high threshold of the edge cut");
    v("edge_width", self.edge_width, IntRange{0, 8}, "half-width the edges are grown by, px");
    v("edge_drop_area", self.edge_drop_area, RealRange{0, 1},
      "share of the frame a region still covers after the cut to be dropped as the room "
      "(at least edge_cut_area)");
    v("edge_close", self.edge_close, IntRange{0, 16},
      "closing radius of the hands the edge cut keeps before they grow back, px (0: none)");
    v("edge_recut_scale", self.edge_recut_scale, RealRange{0, 1},
      "a region still larger than edge_drop_area after the cut is cut again alone with the Canny "
      "thresholds times this before it is dropped (0: dropped at once)");
    v("edge_undo_share", self.edge_undo_share, RealRange{0, 1},
      "a cut whose largest hand keeps at least this share of the region's area is undone: it "
      "parted no room, only the hand's creases (1: never undone)");
    v("edge_memory_frames", self.edge_memory_frames, IntRange{0, 1000},
      "in a sequence, frames a hand that looked whole is known to the edge cut (0: off)");
    v("edge_memory_fingers", self.edge_memory_fingers, IntRange{1, 5},
      "extended fingers (tips and fingers the border cuts) of a hand that looks whole");
    v("edge_memory_grow", self.edge_memory_grow, RealRange{0, 100},
      "a region holding a known hand's palm that grew past this many times its area is cut");
    v("edge_memory_keep", self.edge_memory_keep, RealRange{0, 10},
      "the cut of a known hand is kept when the piece at its palm has this share of its area");
    v("edge_memory_joined", self.edge_memory_joined, RealRange{0, 100},
      "and when that piece shows more extended fingers than the region did, or the region was "
      "this many times the known hand's area (a lone hand is not cut along its creases)");
  }
  void CheckConsistency(const std::string& section) const;
};

// Scale factor from the 480-line reference frame to a frame of `rows` lines.
double FrameScale(int rows);

class SkinSegmenter {
 public:
  explicit SkinSegmenter(const SkinParams& params);

  // bgr: CV_8UC3. mask: CV_8UC1, 255 on skin, cleaned by opening and closing. With
  // bright_pale_fraction above 0, without the bright bound (see ProcessBright).
  void Process(const cv::Mat& bgr, cv::Mat* mask);
  // Process() with the bright bound, for frames in which BrightEdgeShare() finds a pale hand.
  void ProcessBright(const cv::Mat& bgr, cv::Mat* mask);
  // The edge cut: skin of `mask` (Process()'s output for `bgr`) on luminance edges removed,
  // within `area` of the frame (the edges found there alone).
  // `scale` multiplies the Canny thresholds.
  void CutEdges(const cv::Mat& bgr, const cv::Rect& area, cv::Mat* mask, double scale = 1);
  // Whether the bright bound waits for a pale hand.
  bool bright_gated() const {
    return params_.bright_extension > 0 && params_.bright_pale_fraction > 0;
  }
  // Share of the pixels of `bgr` under `region` (CV_8UC1, an ROI of `bgr` at `offset`,
  // which may reach beyond the frame) that are bright (Y >= bright_luma) with Cr below
  // cr_min + pale_band: pale skin's lit side sliding out of the box. A skin-coloured
  // background joined to a hand sits at that edge too, but darker.
  double BrightEdgeShare(const cv::Mat& bgr, const cv::Mat& region, cv::Point offset) const;

  // Adaptive model: learns from the pixels of `bgr` under `core` (CV_8UC1, same size
  // or an ROI of it at `offset`). No-op when adaptive is off.
  void Adapt(const cv::Mat& bgr, const cv::Mat& core, cv::Point offset);

  // Pale skin: when at least pale_fraction of the pixels under `region` (CV_8UC1, the
  // hand's filled region, an ROI of `bgr` at `offset`) lie in the lowest pale_band Cr
  // levels of the box, the pixels of `bgr` within `reach` that pass the box lowered by
  // pale_extension (those below the box only when at least pale_min_luma times as bright
  // as the region's mean), cleaned up as Process() cleans, within `near` px of the
  // region (square distance) and connected to it through each other are added to `mask`
  // (Process()'s output for `bgr`). `seed` is a pixel of the region (frame coordinates).
  // Returns whether `mask` gained pixels.
  bool GrowPaleHand(const cv::Mat& bgr, const cv::Mat& region, cv::Point offset, cv::Point seed,
                    cv::Rect reach, int near, cv::Mat* mask);

  // A learned table of skin chrominance (vision/hand_colour: 256x256 CV_8UC1, row Cb,
  // column Cr, 255 on skin) that decides within `bounds` (cb_min, cb_max, cr_min, cr_max)
  // instead of the box; nullptr: the box again. The table is read, not copied.
  void UseTable(const cv::Mat* table, cv::Vec4i bounds);

  const SkinParams& params() const { return params_; }
  // Mean (Cb, Cr) of the adaptive model and the box in use, for the HUD and tests.
  cv::Vec2d model_mean() const { return mean_; }
  cv::Vec4i box() const { return {box_.cb_min, box_.cb_max, box_.cr_min, box_.cr_max}; }
  bool model_learned() const { return learned_; }

 private:
  void SetBoxModel();
  void SetAdaptiveModel();
  struct RegionChroma {
    long pixels, at_edge;  // under the region; of them below cr_min + pale_band
    long bright_at_edge;   // of those, at least bright_luma bright
    double luma_sum;
  };
  RegionChroma MeasureRegion(const cv::Mat& bgr, const cv::Mat& region, cv::Point offset) const;
  struct Box {
    int cb_min, cb_max, cr_min, cr_max;
    int bright_cr_min, bright_luma;  // Cr from bright_cr_min where Y >= bright_luma
    const cv::Mat* table = nullptr;  // when set, decides for the pixels in the box
  };
  // The box of Process(): the table's bounds while a table is in use.
  Box SegmentBox() const;
  static void Classify(const cv::Mat& bgr, const Box& box, cv::Mat* mask);
  // Classify() with `box`, then CleanUp(): Process() and ProcessBright() differ in the box.
  void Segment(const cv::Mat& bgr, const Box& box, cv::Mat* mask);
  // The vectorised part of a row; returns how many pixels it classified.
  static int ClassifyRowSimd(const uint8_t* bgr, int cols, const Box& box, uint8_t* mask);
  // Opening and closing with the kernels of a frame of `frame_rows` lines; `scratch`
  // holds a pass (a view of mask's size, so that nothing is allocated).
  void CleanUp(int frame_rows, cv::Mat* mask, cv::Mat* scratch);

  SkinParams params_;
  Box box_{};
  const cv::Mat* table_ = nullptr;
  cv::Vec4i table_bounds_;
  cv::Mat scratch_;
  cv::Mat luma_, edges_;                                             // the edge cut
  cv::Mat pale_storage_, pale_scratch_storage_, pale_near_storage_;  // views for pale hands
  std::vector<int> flood_;  // pixel stack of the pale hand's fill
  cv::Mat open_kernel_, close_kernel_;
  int kernel_rows_ = -1;  // frame height the kernels were built for
  bool learned_ = false;
  cv::Vec2d mean_{0, 0};
  cv::Vec2d variance_{0, 0};
};

}  // namespace handar
