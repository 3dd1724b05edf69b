// The foundation's hand features and fingertip tracker measured on synthetic scenes with
// exact ground truth (small versions of `make eval-synth`): fingertip error in pixels,
// detection rate, palm-centre agreement and id swaps. The thresholds are the figures
// reached today with some margin; docs/hand-features.md lists the full evaluation.
#include <gtest/gtest.h>

#include <algorithm>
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

SequenceScore Measure(const SynthParams& params, uint64_t seed, int frames, int step, bool track) {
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
      std::printf(
          "tone %d seed %d: found %d/%d tips, error median %.2f p90 %.2f px, palm %.2f px\n", tone,
          static_cast<int>(seed), s.matched(), s.expected(), s.TipErrorPercentile(0.5),
          s.TipErrorPercentile(0.9), s.PalmErrorPercentile(0.5));
      // Reached: every tip found, medians 1.3-1.9 px, p90 2.6-3.4 px, palm 2.4-3.3 px.
      EXPECT_GE(s.detection_rate(), 0.95) << "tone " << tone << " seed " << seed;
      EXPECT_LE(s.TipErrorPercentile(0.5), 2.5) << "tone " << tone << " seed " << seed;
      EXPECT_LE(s.TipErrorPercentile(0.9), 4.5) << "tone " << tone << " seed " << seed;
      EXPECT_LE(s.PalmErrorPercentile(0.5), 5.0) << "tone " << tone << " seed " << seed;
      EXPECT_EQ(s.hands_found(), s.frames());
    }
}

TEST(FoundationOnSynth, TrackerKeepsFingertipIds) {
  const SequenceScore s = Measure(MarkerScene(2), 31, 36, 1, true);
  std::printf("tracked: found %d/%d tips, error median %.2f px, %d id swaps\n", s.matched(),
              s.expected(), s.TipErrorPercentile(0.5), s.id_swaps());
  // Reached: 180/180 tips, median 5.2 px (the One Euro filter's lag on a moving hand), no
  // id swaps. The thumb reaches the top border in frames 0 and 2, where the hand's tilt
  // holds the little fingertip lower than the thumb's; with five tips the thumb's end is
  // chosen by gap and angle alone (FingerIdentifier::FindThumbEnd), so the hand is named
  // left there too. When the height also counted, those two frames were guessed as right
  // and HandTracker started another hand whose tips all got new ids (three frames with
  // swaps, 12 swaps); the bounds below fail on that.
  EXPECT_GE(s.detection_rate(), 0.95);
  EXPECT_LE(s.TipErrorPercentile(0.5), 6.5);
  EXPECT_LE(s.frames_with_swaps(), 1);
  EXPECT_LE(s.id_swaps(), 5);
}

// Frames of the scene (`frames` of them, `step` apart) in which the detector's tips are
// exactly the right hand's extended fingers.
int FramesWithTheirFingers(const SynthParams& params, uint64_t seed, const SkinParams& skin,
                           int frames, int step) {
  SceneGenerator generator(params, seed);
  HandFeatureParams features;
  features.skin = skin;
  HandFeatureExtractor extractor{features};
  cv::Mat bgr, mask;
  FrameTruth truth;
  std::vector<Hand> hands;
  int right = 0;
  for (int i = 0; i < frames; ++i) {
    generator.Render(i * step, &bgr, &mask, &truth);
    extractor.Process(bgr, &hands);
    const HandTruth& hand = truth.hands.front();
    const FrameScore s = ScoreFrame(hands, hand, truth.intrinsics);
    const int extended =
        static_cast<int>(std::count(hand.extended.begin(), hand.extended.end(), true));
    if (s.hand_found && s.matched == extended && s.spurious == 0) ++right;
  }
  return right;
}

TEST(FoundationOnSynth, GestureShapesShowTheirFingerCounts) {
  // The right hand in each command's shape: the detector's tips are exactly the extended
  // fingers (reached: every frame for these four; zoom_out, with no finger held out, gets
  // spurious tips on about half of its frames, see docs/hand-features.md).
  for (const char* gesture : {"zoom_in", "rotate_x", "rotate_y", "rotate_z"}) {
    SynthParams p = MarkerScene(3);
    p.gesture = gesture;
    EXPECT_GE(FramesWithTheirFingers(p, 41, SkinParams{}, 4, 20), 3) << gesture;
  }
}

TEST(FoundationOnSynth, APaleHandKeepsItsFingers) {
  // Fitzpatrick type 1 under white light: much of the lit side of the fingers falls a few
  // levels below the box's cr_min, so the box alone leaves them ragged and the detector
  // finds tips along them. By default the frame is segmented again with the bright bound
  // (skin.bright_extension, as the hand is pale); grown into those levels instead
  // (skin.pale_extension, off by default: docs/hand-features.md, "Pale and bright skin", says why) they are whole too.
  SkinParams box;
  box.bright_extension = 0;
  SkinParams grow = box;
  grow.pale_extension = 3;
  for (const char* gesture : {"rotate_x", "rotate_y"}) {
    SynthParams p = MarkerScene(1);
    p.gesture = gesture;
    const int bright = FramesWithTheirFingers(p, 43, SkinParams{}, 8, 10);
    const int grown = FramesWithTheirFingers(p, 43, grow, 8, 10);
    const int alone = FramesWithTheirFingers(p, 43, box, 8, 10);
    std::printf(
        "%s, skin type 1: %d/8 frames with their fingers by default, %d/8 grown, %d/8 with the "
        "box alone\n",
        gesture, bright, grown, alone);
    // Reached: 7/8 and 8/8 by default and grown alike, 0/8 and 0/8 with the box alone.
    EXPECT_GE(bright, 6) << gesture;
    EXPECT_GE(grown, 6) << gesture;
    EXPECT_LE(alone, 2) << gesture << ": the scene no longer tests a pale hand";
  }
}

TEST(FoundationOnSynth, FiveTipLeftHandsAreNamedLeft) {
  // The marker hand over a plain grey photo at every distance, tilt and roll the generator
  // draws (hanging hands among them): wherever all five tips are found and nothing else,
  // the identity names it the left hand. By the angular gaps alone 16 % of such frames were
  // named right (docs/hand-features.md); the thumb's width names 99 % left.
  SynthParams params;
  params.backgrounds = {DataPath("tests/data/plain/grey.png")};
  int five = 0, left = 0;
  for (const char* sequence : {"smooth", "static"})
    for (uint64_t seed = 100; seed <= 104; ++seed) {
      params.sequence = sequence;
      SceneGenerator generator(params, seed);
      HandFeatureExtractor extractor{HandFeatureParams()};
      cv::Mat bgr, mask;
      FrameTruth truth;
      std::vector<Hand> hands;
      for (int i = 0; i < 30; i += 3) {
        generator.Render(i, &bgr, &mask, &truth);
        extractor.Process(bgr, &hands);
        const FrameScore s = ScoreFrame(hands, truth.hands.front(), truth.intrinsics);
        if (s.expected != 5 || s.matched != 5 || s.spurious != 0) continue;
        ++five;
        left += hands[static_cast<size_t>(s.hand_index)].side == HandSide::kLeft;
      }
    }
  std::printf("%d of %d five-tip frames named left\n", left, five);
  ASSERT_GE(five, 40);
  EXPECT_GE(left, 0.95 * five);
}

}  // namespace
}  // namespace handar
