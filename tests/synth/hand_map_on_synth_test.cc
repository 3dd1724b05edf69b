// The hand map network (vision/hand_map) on synthetic scenes with exact ground truth:
// how much of the true hand it covers and how little of the room, over the bundled
// photos (none of which the network was trained on: it learns from the pool's tuning
// half), on seeds no training run used. docs/vision.md, "The hand map", has the figures
// over the pool's test half.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/paths.h"
#include "synth/scene_generator.h"
#include "vision/hand_features.h"
#include "vision/hand_map.h"
#include "vision/skin_segmenter.h"

namespace handar {
namespace {

HandMapParams On() {
  HandMapParams p;
  p.enabled = true;
  p.grow = 0;
  return p;
}

TEST(HandMap, InputKeepsTheFramesProportionsInMultiplesOfEight) {
  EXPECT_EQ(HandMap::InputSize({640, 480}), cv::Size(160, 120));
  EXPECT_EQ(HandMap::InputSize({320, 240}), cv::Size(160, 120));
  // 1280x720: 120 lines, 213.3 columns, rounded to 27 eights.
  EXPECT_EQ(HandMap::InputSize({1280, 720}), cv::Size(216, 120));
  EXPECT_EQ(HandMap::InputSize({480, 640}), cv::Size(88, 120));
}

TEST(HandMap, AMissingOrWrongNetworkIsAnInputError) {
  HandMapParams p = On();
  p.model = "/nonexistent/hand_map.onnx";
  try {
    HandMap map(p);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("hand_map: cannot read the network"), std::string::npos)
        << e.what();
  }
  // A file that is no network.
  p.model = DataPath("assets/backgrounds/board.jpg");
  EXPECT_THROW(HandMap{p}, Error);
  p.enabled = false;  // off: the file is never read
  EXPECT_NO_THROW(HandMap{p});
}

// Hand-made masks: a region 90 % inside the map is kept whole, one 50 % inside keeps
// only its pixels in the map, and a region outside the map goes.
TEST(HandMap, TheGateKeepsRegionsMostlyInTheMapWhole) {
  HandMapParams p;
  p.keep_share = 0.8;
  HandMap gate(p);  // off: Gate needs no network
  cv::Mat mask = cv::Mat::zeros(40, 100, CV_8UC1), map = cv::Mat::zeros(40, 100, CV_8UC1);
  mask(cv::Rect(0, 0, 10, 10)).setTo(255);  // A: 100 px, 90 inside
  map(cv::Rect(0, 0, 10, 9)).setTo(255);
  mask(cv::Rect(20, 0, 20, 10)).setTo(255);  // B: 200 px, 100 inside
  map(cv::Rect(20, 0, 10, 10)).setTo(255);
  mask(cv::Rect(60, 20, 10, 10)).setTo(255);  // C: 100 px, none inside
  gate.Gate(map, &mask);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(0, 0, 10, 10))), 100);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(20, 0, 20, 10))), 100);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(20, 0, 10, 10))), 100);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(60, 20, 10, 10))), 0);
  EXPECT_EQ(cv::countNonZero(mask), 200);
}

// Over the five bundled photos, every sequence kind: the share of the true hand pixels
// the map holds (recall) and the share of the map that is hand (precision); beside it,
// the share of the colour box's skin that is hand, alone and gated by the map.
TEST(HandMap, CoversTheHandAndLittleOfTheRoom) {
  HandMap map(On());
  SkinSegmenter box{SkinParams()};
  double hand = 0, held = 0, shown = 0, skin = 0, skin_hand = 0, gated = 0, gated_hand = 0;
  cv::Mat bgr, mask, out, skin_mask;
  FrameTruth truth;
  int seed = 41;
  for (const char* sequence : {"smooth", "fast", "flip", "two-hands", "in-front"}) {
    SynthParams params;
    params.sequence = sequence;
    SceneGenerator generator(params, static_cast<uint64_t>(seed++));
    for (int i = 0; i < 30; i += 10) {
      generator.Render(i, &bgr, &mask, &truth);
      map.Process(bgr, &out);
      ASSERT_EQ(out.size(), bgr.size());
      ASSERT_EQ(out.type(), CV_8UC1);
      hand += cv::countNonZero(mask);
      held += cv::countNonZero(mask & out);
      shown += cv::countNonZero(out);
      box.Process(bgr, &skin_mask);
      skin += cv::countNonZero(skin_mask);
      skin_hand += cv::countNonZero(skin_mask & mask);
      gated += cv::countNonZero(skin_mask & out);
      gated_hand += cv::countNonZero(skin_mask & out & mask);
    }
  }
  const double recall = held / hand, precision = held / shown;
  std::printf("hand map: recall %.3f, precision %.3f; skin that is hand: box %.3f, gated %.3f\n",
              recall, precision, skin_hand / skin, gated_hand / gated);
  // Reached: recall 0.989, precision 0.897; the box 0.633, gated 0.954.
  EXPECT_GT(recall, 0.95);
  EXPECT_GT(precision, 0.8);
  EXPECT_GT(gated_hand / gated, skin_hand / skin + 0.2);
}

}  // namespace
}  // namespace handar
