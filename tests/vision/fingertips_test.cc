#include "vision/fingertips.h"

#include <gtest/gtest.h>

#include "synth/silhouette.h"
#include "vision/hand_extractor.h"

namespace handar {
namespace {

TEST(Fingertips, OpenHandSilhouette) {
  SilhouetteSpec spec;
  cv::Mat mask;
  const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
  HandExtractor extractor{HandExtractorParams{}};
  std::vector<Hand> hands;
  extractor.Process(mask, &hands);
  ASSERT_EQ(hands.size(), 1u);
  FingertipDetector detector{FingertipParams{}};
  detector.Process(extractor.region(0), mask.size(), &hands[0]);
  EXPECT_EQ(hands[0].fingertips.size(), 5u);
}

}  // namespace
}  // namespace handar
