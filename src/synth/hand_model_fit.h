// The bundled hand model as the detector sees the synthetic marker hand: each fingertip is
// the hand-frame point nearest to the viewing rays of the detector's tips over rendered
// frames whose poses are known (the triangulation `handar calibrate-hand` does with a
// chessboard's poses, here with the generator's). The detector places a tip at the end
// of the finger's silhouette, which lies off the generator's fingertip by 1-2 mm in a
// direction that differs per finger (the thumb, turned sideways, the most); a model of
// the silhouette ends fits the detected tips without that bias (docs/pose.md, "Hand model").
#pragma once

#include <array>
#include <cstdint>

#include "synth/scene_generator.h"
#include "vision/hand_features.h"
#include "vision/hand_model.h"

namespace handar {

struct HandModelFitSpec {
  uint64_t seed = 3;     // not the seed of make eval-pose's scenes
  int views = 120;       // frames rendered
  int frame_step = 5;    // frames apart along the smooth sequence (varied poses)
  double match_px = 15;  // a detected tip within this of a projected fingertip is that finger
};

struct HandModelFit {
  HandModel model;
  std::array<int, 5> rays{};       // detected tips used per finger
  std::array<double, 5> rms_px{};  // RMS reprojection of the fitted tips over their views
};

// Renders the views (the outstretched left hand of `synth`'s smooth sequence), detects
// them with `features`, and triangulates each finger's tip in the hand frame; the palm
// centre stays at the origin. InputError when a finger is seen in fewer than 10 views.
HandModelFit FitHandModelToDetector(const SynthParams& synth, const HandFeatureParams& features,
                                    const HandModelFitSpec& spec);

}  // namespace handar
