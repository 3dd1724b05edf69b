// The still camera's background (beyond 004; the per-pixel model of 003 section 4.1):
// every pixel keeps the mean and spread of its colour (Y, Cb, Cr) over the frames in
// which it stayed the same, and once it has stayed the same for learn_frames frames it
// is background: a skin-coloured wall, table or door that never moves stops being skin.
// A pixel matches its model while its colour lies within match_sigma standard
// deviations; a darker pixel of the same chrominance is the model's surface in shadow
// (003's shadow test by luminance) and matches too.
//
// Nothing is learned from empty rooms: the hand may be in view from the first frame.
// What protects a hand held still from becoming background is its shape: the pixels of
// its region near its skeleton (the palm disc, each finger from the palm to beyond its
// tip, the forearm) never start to count, so a patch of wall joined to the hand farther
// out is still learned. Only a hand that has moved is protected (a patch of wall shaped
// like a hand never changes colour), and it stays protected while it is found where it
// was; a hand held still from the first frame is protected by its fingertips. A pixel
// that changes starts again; a learned pixel the hand covers keeps its model, and one
// covered for longer than forget_frames starts again (something was put down there). When most learned pixels change at once (the camera moved, the
// exposure jumped) the whole model starts again. The model runs at half resolution on
// frames at least model_min_cols wide (a 2x2 mean also halves the noise).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/types.h"

namespace handar {

struct StillBackgroundParams {
  bool enabled = true;     // in sequences only: single images never learn
  int learn_frames = 5;    // frames a pixel must stay the same to be background
  int forget_frames = 90;  // frames a learned pixel may be covered before it starts again
  double rate = 0.05;      // weight of the newest frame in a learned pixel's mean
  double match_sigma = 4;  // colour distance that still matches, standard deviations
  double luma_sigma_min = 3, chroma_sigma_min = 2.5;  // spread floors, grey levels
  double shadow_luma_min = 0.6;  // shadow: luminance down to this ratio of the mean's
  double shadow_sigma = 2;       // with chrominance within this many standard deviations
  double reset_fraction = 0.5;   // learned pixels changing at once that restart the model
  int model_min_cols = 480;      // frames this wide or wider: the model at half resolution
  // The skeleton of a hand (palm radii r): palm disc, finger capsules, forearm capsule.
  double protect_palm = 2, protect_finger = 0.6, protect_arm = 1.2, protect_arm_length = 20;
  // Which hands are protected: one that moved (at least life_fraction of its pixels
  // changed colour in the last life_frames frames), one with at least that share of its
  // pixels protected in the frame before, and, while the model is younger than
  // learn_frames, one with at least protect_min_tips fingertips or fingers the border cuts
  // (a hand held still from the first frame).
  int life_frames = 30;
  double life_fraction = 0.1;
  int protect_min_tips = 3;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("enabled", self.enabled, "learn the still background of a sequence and drop it from skin");
    v("learn_frames", self.learn_frames, IntRange{1, 250},
      "frames a pixel must stay the same to be background");
    v("forget_frames", self.forget_frames, IntRange{1, 250},
      "frames a learned pixel may be covered before it is learned again");
    v("rate", self.rate, RealRange{0.001, 1}, "update weight of the newest frame");
    v("match_sigma", self.match_sigma, RealRange{0.5, 50},
      "colour distance that matches the model, standard deviations");
    v("luma_sigma_min", self.luma_sigma_min, RealRange{0.1, 100}, "luminance spread floor");
    v("chroma_sigma_min", self.chroma_sigma_min, RealRange{0.1, 100}, "chrominance spread floor");
    v("shadow_luma_min", self.shadow_luma_min, RealRange{0, 1},
      "darkest luminance ratio that is the surface in shadow (1: no shadow test)");
    v("shadow_sigma", self.shadow_sigma, RealRange{0, 50},
      "chrominance distance of a shadow, standard deviations");
    v("reset_fraction", self.reset_fraction, RealRange{0, 1},
      "share of learned pixels changing at once that restarts the model");
    v("model_min_cols", self.model_min_cols, IntRange{1, 1 << 20},
      "frames at least this wide are modelled at half resolution");
    v("protect_palm", self.protect_palm, RealRange{0, 10},
      "protected palm disc, palm radii (0: no hand protected)");
    v("protect_finger", self.protect_finger, RealRange{0, 10},
      "half-width of a protected finger, palm radii");
    v("protect_arm", self.protect_arm, RealRange{0, 10},
      "half-width of the protected forearm, palm radii");
    v("protect_arm_length", self.protect_arm_length, RealRange{0, 50},
      "length of the protected forearm from the palm centre, palm radii");
    v("life_frames", self.life_frames, IntRange{1, 254},
      "frames back in which a hand's pixels must have changed for it to count as moving");
    v("life_fraction", self.life_fraction, RealRange{0, 1},
      "share of a hand's pixels that must have changed for it to count as moving");
    v("protect_min_tips", self.protect_min_tips, IntRange{0, 5},
      "fingertips that protect a hand before the model has learned anything");
  }
};

class StillBackground {
 public:
  explicit StillBackground(const StillBackgroundParams& params);

  // Classifies `bgr` (CV_8UC3) against the model; Remove() and Learn() use the result.
  void Observe(const cv::Mat& bgr);
  // Skin pixels of `mask` (CV_8UC1, `bgr`'s size) that are learned background matching
  // the observed frame set to 0 (protection only keeps pixels from being learned).
  // Returns how many were removed.
  int Remove(cv::Mat* mask) const;
  // Learning the observed frame: the hands to protect first, one ProtectHand() call
  // each (frame coordinates; `region` is its filled region, an ROI of the frame at
  // `offset`, as vision/hand_extractor gives it), then Learn().
  void BeginProtect();
  // Returns whether the hand was protected.
  bool ProtectHand(const Hand& hand, const cv::Mat& region, cv::Point offset);
  void Learn();
  void Reset();

  // Model-resolution images, for tests and the HUD: 255 where learned background
  // matched the last observed frame; the count of frames each pixel stayed the same.
  const cv::Mat& still() const { return still_; }
  const cv::Mat& age() const { return age_; }
  int shrink() const { return shrink_; }
  const StillBackgroundParams& params() const { return params_; }

 private:
  // The observed frame at model resolution, in YCrCb: 2x2 means when shrink_ is 2.
  void Shrink(const cv::Mat& bgr);

  StillBackgroundParams params_;
  int shrink_ = 1;
  int frames_ = 0;  // frames observed since the model started
  cv::Mat ycrcb_;                  // the observed frame at model resolution
  cv::Mat mean_, spread_;          // CV_32FC3 mean (Y, Cr, Cb); CV_32FC2 variance (Y, chroma)
  cv::Mat age_, covered_;          // CV_8U: frames the same; frames a learned pixel differed
  cv::Mat changed_;                // CV_8U: frames since the pixel last changed colour
  cv::Mat match_, still_;          // CV_8U: the observed frame matched; and learned
  cv::Mat protect_, skeleton_;     // CV_8U: the last hands' pixels near their skeletons
  cv::Mat last_protect_;           // CV_8U: protect_ of the frame before
  bool observed_ = false;
};

}  // namespace handar
