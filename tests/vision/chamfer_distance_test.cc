// ChamferDistance against cv::distanceTransform(DIST_L2, DIST_MASK_5, CV_32F): identical
// values on random masks and edge cases (the empty mask is all background: zeros; a mask
// without background keeps OpenCV's "far" value).
#include "vision/chamfer_distance.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vision/random_mask.h"

namespace handar {
namespace {

void ExpectSameAsOpenCv(const cv::Mat& mask, ChamferDistance* ours) {
  cv::Mat expected, distance;
  cv::distanceTransform(mask, expected, cv::DIST_L2, cv::DIST_MASK_5, CV_32F);
  ours->Compute(mask, &distance);
  ASSERT_EQ(distance.size(), expected.size());
  ASSERT_EQ(distance.type(), CV_32FC1);
  EXPECT_EQ(cv::norm(distance, expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(std::memcmp(distance.data, expected.data, expected.total() * sizeof(float)), 0);
}

TEST(ChamferDistance, MatchesDistanceTransformOnRandomMasks) {
  ChamferDistance ours;
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(97, 53), cv::Size(5, 7), cv::Size(1, 1)})
    for (int seed = 0; seed < 4; ++seed) {
      SCOPED_TRACE(testing::Message() << size << " seed " << seed);
      ExpectSameAsOpenCv(RandomMask(size, 200 + seed, 6 + 4 * seed, 2 * seed), &ours);
    }
}

TEST(ChamferDistance, MatchesDistanceTransformOnEdgeCases) {
  ChamferDistance ours;
  int k = 0;
  for (const cv::Mat& mask : EdgeCaseMasks()) {
    SCOPED_TRACE(testing::Message() << "edge case " << k++);
    ExpectSameAsOpenCv(mask, &ours);
  }
}

TEST(ChamferDistance, KnownValuesOfTheMask) {
  // One background pixel in the middle: the axial, diagonal and knight's steps.
  cv::Mat mask(7, 7, CV_8UC1, cv::Scalar(255));
  mask.at<uint8_t>(3, 3) = 0;
  ChamferDistance ours;
  cv::Mat distance;
  ours.Compute(mask, &distance);
  EXPECT_EQ(distance.at<float>(3, 3), 0.0f);
  EXPECT_NEAR(distance.at<float>(3, 4), 1.0, 1e-4);
  EXPECT_NEAR(distance.at<float>(4, 4), 1.4, 1e-4);
  EXPECT_NEAR(distance.at<float>(4, 5), 2.1969, 1e-4);
  EXPECT_NEAR(distance.at<float>(3, 6), 3.0, 1e-4);
}

}  // namespace
}  // namespace handar
