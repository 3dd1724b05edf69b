// The hand-feature chain on real photos with known labels (the sign-digit set).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "bench/sign_digits_eval.h"

namespace handar {
namespace {

TEST(SignDigits, ExtendedFingerCountsAreExact) {
  const FingerCountResult r =
      EvaluateFingerCounts(std::string(HANDAR_TEST_DATA) + "/sign-digits", HandFeatureParams{});
  ASSERT_EQ(r.total_images(), 312);
  for (const std::string& miss : r.misses) std::cout << "  miss " << miss << "\n";
  EXPECT_GE(r.overall_rate(), 0.85);
  const int easy = r.exact[1] + r.exact[2] + r.exact[3];
  const int easy_images = r.images[1] + r.images[2] + r.images[3];
  EXPECT_GE(static_cast<double>(easy) / easy_images, 0.95);
  for (int digit : {1, 2, 3}) EXPECT_GE(r.rate(digit), 0.95) << "digit " << digit;
}

TEST(SignDigits, SkinBoxHoldsTheHandAndNotTheBackground) {
  const ChromaPercentiles c =
      MeasureChroma(std::string(HANDAR_TEST_DATA) + "/sign-digits", HandFeatureParams{});
  EXPECT_GE(c.skin_in_box, 0.97);
  EXPECT_LE(c.background_in_box, 0.001);
  // The trap of eq. 2 of 004: skin has Cb below 128 under eq. 1 with the +128 offset.
  EXPECT_LT(c.skin_cb[2], 128);
}

TEST(SignDigits, DevPhotosAreRightHandsWithThumbOnTheRight) {
  // Digit 5 (open palm, palm toward the camera): every photo is a right hand.
  HandFeatureExtractor extractor{HandFeatureParams{}};
  std::vector<Hand> hands;
  int right = 0, seen = 0;
  for (const char* name : {"IMG_1123.JPG", "IMG_1133.JPG", "IMG_1153.JPG", "IMG_1184.JPG",
                           "IMG_1194.JPG", "IMG_1204.JPG", "IMG_1214.JPG"}) {
    extractor.Process(cv::imread(std::string(HANDAR_TEST_DATA) + "/sign-digits/5/" + name), &hands);
    ASSERT_FALSE(hands.empty()) << name;
    ++seen;
    right += hands[0].side == HandSide::kRight;
  }
  EXPECT_EQ(right, seen);
}

}  // namespace
}  // namespace handar
