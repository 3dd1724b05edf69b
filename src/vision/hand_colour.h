// The colour of this user's hand in this light (beyond 004): a 2D (Cb, Cr) histogram of
// the confirmed hand's core against one of the rest of the frame, learned online. A hand
// is confirmed when its fingertips and palm agree with the hand model (a pose that fits
// all six points, app/pose_pipeline); its core is what lies near its skeleton (the palm
// disc and a thin line from the palm centre to each fingertip), the rest of the frame
// outside the hand's wider skeleton is the background it must stand out from. A
// chrominance is the hand's when its share of the hand's pixels is at least min_ratio
// times its share of the background's and not negligible: the table that says so
// replaces the fixed box of vision/skin_segmenter within that box grown by `margin`, so
// a beige wall whose colour the hand never had stops being skin, a pale hand outside
// the box becomes skin, and nothing far from skin ever does. Without a confirmed hand
// for forget_frames frames the model is dropped and the box decides again.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>

#include "core/params.h"
#include "core/types.h"

namespace handar {

struct HandColourParams {
  bool enabled = false;        // in sequences only: single images never learn
  double rate = 0.2;           // weight of the newest confirmed frame in the histograms
  double min_ratio = 1.0;      // hand share / background share a chrominance needs
  double min_share = 0.0005;   // and at least this share of the hand's pixels (per bin)
  int margin = 12;             // the table stays in the skin box grown by this, levels
  int min_core_pixels = 150;   // fewer core pixels: no update
  int forget_frames = 90;      // frames without a confirmed hand before the box again
  double confirm_rms_px = 3;   // a pose fitting all points this well confirms the hand
  double core_palm = 0.8, core_finger = 0.12;  // the core: palm disc, finger lines (radii)
  // Outside this skeleton the frame is background (palm radii).
  double exclude_palm = 1.8, exclude_finger = 0.5, exclude_arm = 1.3;
  int background_step = 3;     // every this many rows and columns of the background

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("enabled", self.enabled, "learn the hand's colour from confirmed hands in sequences");
    v("rate", self.rate, RealRange{0.001, 1}, "update weight of the newest confirmed frame");
    v("min_ratio", self.min_ratio, RealRange{0, 1000},
      "hand share over background share a chrominance needs to be skin");
    v("min_share", self.min_share, RealRange{0, 1},
      "least share of the hand's pixels in a chrominance bin for it to be skin");
    v("margin", self.margin, IntRange{0, 128},
      "levels the learned colours may lie outside the skin box");
    v("min_core_pixels", self.min_core_pixels, IntRange{1, 1 << 30},
      "core pixels a confirmed hand needs for an update");
    v("forget_frames", self.forget_frames, IntRange{1, 1 << 20},
      "frames without a confirmed hand before the model is dropped");
    v("confirm_rms_px", self.confirm_rms_px, RealRange{0, 100},
      "RMS reprojection error of a pose on all points that confirms the hand, px");
    v("core_palm", self.core_palm, RealRange{0, 10}, "core palm disc, palm radii");
    v("core_finger", self.core_finger, RealRange{0, 10},
      "half-width of the core line to each fingertip, palm radii");
    v("exclude_palm", self.exclude_palm, RealRange{0, 10},
      "palm disc left out of the background, palm radii");
    v("exclude_finger", self.exclude_finger, RealRange{0, 10},
      "half-width of each finger left out of the background, palm radii");
    v("exclude_arm", self.exclude_arm, RealRange{0, 10},
      "half-width of the forearm left out of the background, palm radii");
    v("background_step", self.background_step, IntRange{1, 64},
      "background pixels sampled every this many rows and columns");
  }
};

class HandColour {
 public:
  // `box`: the skin box (cb_min, cb_max, cr_min, cr_max) the table stays near.
  HandColour(const HandColourParams& params, cv::Vec4i box);

  // Learns from a confirmed hand of `bgr` (CV_8UC3): `hand` in pixels that `scale` maps to
  // bgr's, `region` its filled region (CV_8UC1, an ROI of bgr at `offset`). Returns
  // whether it updated.
  bool Learn(const cv::Mat& bgr, const Hand& hand, float scale, const cv::Mat& region,
             cv::Point offset);
  // One frame passed (call once per frame, before Learn): the model ages.
  void Tick();
  void Forget();

  bool learned() const { return learned_; }
  // 256x256 CV_8UC1, row Cb, column Cr: 255 where the chrominance is the hand's.
  const cv::Mat& table() const { return table_; }
  // The box the table lies in (the skin box grown by the margin).
  cv::Vec4i bounds() const { return bounds_; }
  const HandColourParams& params() const { return params_; }

 private:
  static constexpr int kBins = 64, kShift = 2;  // 4 chrominance levels per bin
  using Histogram = std::array<float, kBins * kBins>;
  void BuildTable();

  HandColourParams params_;
  cv::Vec4i bounds_;
  Histogram hand_{}, background_{};  // shares, summing to 1 once learned
  Histogram counts_{}, rest_{};      // this frame's counts
  cv::Mat core_, exclude_, table_;
  bool learned_ = false;
  int idle_frames_ = 0;
};

}  // namespace handar
