// LinearUpsampler against cv::resize(INTER_LINEAR) on random and edge-case images.
#include "vision/upsample.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace handar {
namespace {

TEST(LinearUpsampler, MatchesOpenCvsResizeWithinOneLevel) {
  cv::RNG rng(7);
  LinearUpsampler upsampler;
  cv::Mat ours, expected;
  int64_t values = 0, differing = 0;
  const cv::Size sizes[] = {{160, 120}, {37, 23}, {1, 1}, {1, 9}, {11, 1}, {2, 2}};
  for (const cv::Size size : sizes) {
    cv::Mat image(size, CV_8UC3);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    image.col(0).setTo(cv::Scalar(0, 255, 0));  // hard edges at the border
    for (int factor : {1, 2, 3, 4, 7}) {
      upsampler.Process(image, factor, &ours);
      cv::resize(image, expected, cv::Size(), factor, factor, cv::INTER_LINEAR);
      ASSERT_EQ(ours.size(), expected.size()) << size << " x" << factor;
      EXPECT_LE(cv::norm(ours, expected, cv::NORM_INF), 1) << size << " x" << factor;
      cv::Mat differ;
      cv::compare(ours.reshape(1), expected.reshape(1), differ, cv::CMP_NE);
      values += static_cast<int64_t>(differ.total());
      differing += cv::countNonZero(differ);
    }
  }
  // Most values agree exactly (measured: about one in ten differs, by one level).
  std::printf("  %lld of %lld values differ by one level\n", static_cast<long long>(differing),
              static_cast<long long>(values));
  EXPECT_LT(differing, values / 6);
}

TEST(LinearUpsampler, HandComputedValues) {
  // One row 0, 100: x2 gives centres at -0.25, 0.25, 0.75, 1.25 -> 0, 25, 75, 100.
  cv::Mat row(1, 2, CV_8UC3);
  row.at<cv::Vec3b>(0, 0) = {0, 0, 0};
  row.at<cv::Vec3b>(0, 1) = {100, 200, 40};
  LinearUpsampler upsampler;
  cv::Mat out;
  upsampler.Process(row, 2, &out);
  ASSERT_EQ(out.size(), cv::Size(4, 2));
  for (int y = 0; y < 2; ++y) {
    EXPECT_EQ(out.at<cv::Vec3b>(y, 0), cv::Vec3b(0, 0, 0));
    EXPECT_EQ(out.at<cv::Vec3b>(y, 1), cv::Vec3b(25, 50, 10));
    EXPECT_EQ(out.at<cv::Vec3b>(y, 2), cv::Vec3b(75, 150, 30));
    EXPECT_EQ(out.at<cv::Vec3b>(y, 3), cv::Vec3b(100, 200, 40));
  }
}

}  // namespace
}  // namespace handar
