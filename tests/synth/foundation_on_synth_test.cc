// The foundation's hand features and fingertip tracker measured on synthetic scenes with
// exact ground truth (small versions of `make eval-synth`): fingertip error in pixels,
// detection rate, palm-centre agreement and id swaps. The thresholds are the figures
// reached today with some margin; README lists the full evaluation.
#include <gtest/gtest.h>

#include "synth/detection_score.h"
#include "synth/scene_generator.h"
#include "vision/fingertip_tracker.h"
#include "vision/hand_features.h"

namespace handar {
namespace {

// The marker hand as it is meant to be shown: facing the camera within 25 degrees, fingers
// up within 30, at arm's length, on a light-to-medium skin tone.
SynthParams MarkerScene(int skin_tone) {
  SynthParams p;
  p.sequence = "smooth";
  p.tilt_max_deg = 25;
  p.inplane_max_deg = 30;
  p.distance_min_mm = 400;
  p.distance_max_mm = 650;
  p.skin_tone = skin_tone;
  return p;
}

SequenceScore Measure(const SynthParams& params, uint64_t seed, int frames, int step,
                      bool track) {
  SceneGenerator generator(params, seed);
  HandFeatureExtractor extractor{HandFeatureParams()};
  HandTracker tracker{FingertipTrackerParams()};
  SequenceScore score;
  cv::Mat bgr, mask;
  FrameTruth truth;
  std::vector<Hand> hands;
  for (int i = 0; i < frames; ++i) {
    generator.Render(i * step, &bgr, &mask, &truth);
    extractor.Process(bgr, &hands);
    if (track) tracker.Process(truth.t, &hands);
    score.Add(ScoreFrame(hands, truth.hands.front(), truth.intrinsics));
  }
  return score;
}

TEST(FoundationOnSynth, FingertipsOfTheMarkerHand) {
  for (int tone : {2, 3})
    for (uint64_t seed : {21u, 22u}) {
      const SequenceScore s = Measure(MarkerScene(tone), seed, 8, 9, false);
      EXPECT_GE(s.detection_rate(), 0.8) << "tone " << tone << " seed " << seed;
      EXPECT_LE(s.TipErrorPercentile(0.5), 6.0) << "tone " << tone << " seed " << seed;
      EXPECT_LE(s.TipErrorPercentile(0.9), 12.0) << "tone " << tone << " seed " << seed;
      EXPECT_LE(s.PalmErrorPercentile(0.5), 10.0) << "tone " << tone << " seed " << seed;
      EXPECT_EQ(s.hands_found(), s.frames());
    }
}

TEST(FoundationOnSynth, TrackerKeepsFingertipIds) {
  const SequenceScore s = Measure(MarkerScene(2), 31, 36, 1, true);
  EXPECT_GE(s.detection_rate(), 0.8);
  EXPECT_LE(s.id_swaps(), 3);
}

}  // namespace
}  // namespace handar
