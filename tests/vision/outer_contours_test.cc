// OuterContours against cv::findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE): the same
// contours, point for point and in the same order, on random masks and edge cases.
#include "vision/outer_contours.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vision/random_mask.h"

namespace handar {
namespace {

void ExpectSameAsOpenCv(const cv::Mat& mask, OuterContours* ours) {
  std::vector<std::vector<cv::Point>> expected;
  cv::findContours(mask, expected, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ours->Trace(mask);
  ASSERT_EQ(ours->count(), static_cast<int>(expected.size()));
  for (int i = 0; i < ours->count(); ++i)
    EXPECT_EQ(ours->contour(i), expected[i]) << "contour " << i;
}

TEST(OuterContours, MatchFindContoursOnRandomMasks) {
  OuterContours ours;  // one tracer for all: reused buffers must not leak between masks
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(97, 53), cv::Size(5, 7), cv::Size(1, 1)})
    for (int seed = 0; seed < 6; ++seed) {
      SCOPED_TRACE(testing::Message() << size << " seed " << seed);
      ExpectSameAsOpenCv(RandomMask(size, 100 + seed, 12, 4 * seed), &ours);
    }
}

TEST(OuterContours, MatchFindContoursOnEdgeCases) {
  OuterContours ours;
  int k = 0;
  for (const cv::Mat& mask : EdgeCaseMasks()) {
    SCOPED_TRACE(testing::Message() << "edge case " << k++);
    ExpectSameAsOpenCv(mask, &ours);
  }
}

TEST(OuterContours, AnyNonZeroValueIsForegroundAndRoisWork) {
  cv::Mat big = RandomMask({120, 90}, 5);
  big.setTo(7, big == 255);
  OuterContours ours;
  ExpectSameAsOpenCv(big(cv::Rect(13, 9, 70, 61)), &ours);
}

}  // namespace
}  // namespace handar
