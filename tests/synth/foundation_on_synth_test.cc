// The foundation's hand features and fingertip tracker measured on synthetic scenes with
// exact ground truth (small versions of `make eval-synth`): fingertip error in pixels,
// detection rate, palm-centre agreement and id swaps. The thresholds are the figures
// reached today with some margin; README lists the full evaluation.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/paths.h"
#include "synth/detection_score.h"
#include "synth/scene_generator.h"
#include "vision/fingertip_tracker.h"
#include "vision/hand_features.h"

namespace handar {
namespace {

// The marker hand as it is meant to be shown: facing the camera within 25 degrees, fingers
// up within 30, at arm's length, on a light-to-medium skin tone, over the two bundled
// photos without skin-coloured regions (the others are measured in make eval-synth).
SynthParams MarkerScene(int skin_tone) {
  SynthParams p;
  p.sequence = "smooth";
  p.tilt_max_deg = 25;
  p.inplane_max_deg = 30;
  p.distance_min_mm = 400;
  p.distance_max_mm = 650;
  p.skin_tone = skin_tone;
  p.backgrounds = {DataPath("assets/backgrounds/board.jpg"),
                   DataPath("assets/backgrounds/starry_night.jpg")};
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
      std::printf("tone %d seed %d: found %d/%d tips, error median %.2f p90 %.2f px, palm %.2f px\n",
                  tone, static_cast<int>(seed), s.matched(), s.expected(), s.TipErrorPercentile(0.5),
                  s.TipErrorPercentile(0.9), s.PalmErrorPercentile(0.5));
      // Reached: every tip found, medians 1.3-1.9 px, p90 3.2-4.3 px, palm 4.3-10.2 px.
      EXPECT_GE(s.detection_rate(), 0.95) << "tone " << tone << " seed " << seed;
      EXPECT_LE(s.TipErrorPercentile(0.5), 2.5) << "tone " << tone << " seed " << seed;
      EXPECT_LE(s.TipErrorPercentile(0.9), 5.5) << "tone " << tone << " seed " << seed;
      EXPECT_LE(s.PalmErrorPercentile(0.5), 12.0) << "tone " << tone << " seed " << seed;
      EXPECT_EQ(s.hands_found(), s.frames());
    }
}

TEST(FoundationOnSynth, TrackerKeepsFingertipIds) {
  const SequenceScore s = Measure(MarkerScene(2), 31, 36, 1, true);
  std::printf("tracked: found %d/%d tips, error median %.2f px, %d id swaps\n", s.matched(),
              s.expected(), s.TipErrorPercentile(0.5), s.id_swaps());
  // Reached: 180/180 tips, median 5.1 px (the One Euro filter's lag on a moving hand), and
  // swaps in the first three frames only: a spurious sixth tip takes the thumb's id once,
  // then the HandTracker starts a new hand, renumbering every tip, when the hand's side
  // turns from unknown to left as its thumb is first identified.
  EXPECT_GE(s.detection_rate(), 0.95);
  EXPECT_LE(s.TipErrorPercentile(0.5), 6.5);
  EXPECT_LE(s.frames_with_swaps(), 2);
  EXPECT_LE(s.id_swaps(), 5);
}

}  // namespace
}  // namespace handar
