// The square morphology against OpenCV's morphologyEx with a MORPH_RECT kernel: identical
// pixels on random masks (noise and blobs touching the border), radii 1-9, odd sizes.
#include "vision/square_morphology.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vision/random_mask.h"

namespace handar {
namespace {

TEST(SquareMorphology, MatchesOpenCvMorphologyEx) {
  cv::Mat buffer;
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(97, 53), cv::Size(5, 7), cv::Size(1, 1)})
    for (int radius = 1; radius <= 9; radius += 2)
      for (const int op : {cv::MORPH_ERODE, cv::MORPH_DILATE, cv::MORPH_OPEN, cv::MORPH_CLOSE}) {
        SCOPED_TRACE(testing::Message() << size << " r=" << radius << " op=" << op);
        const cv::Mat mask = RandomMask(size, 7 * radius + op);
        const cv::Mat kernel =
            cv::getStructuringElement(cv::MORPH_RECT, {2 * radius + 1, 2 * radius + 1});
        cv::Mat expected;
        cv::morphologyEx(mask, expected, op, kernel);
        cv::Mat ours = mask.clone();
        if (op == cv::MORPH_ERODE) SquareErode(radius, &ours, &buffer);
        if (op == cv::MORPH_DILATE) SquareDilate(radius, &ours, &buffer);
        if (op == cv::MORPH_OPEN) SquareOpen(radius, &ours, &buffer);
        if (op == cv::MORPH_CLOSE) SquareClose(radius, &ours, &buffer);
        EXPECT_EQ(cv::countNonZero(ours != expected), 0);
      }
}

TEST(SquareMorphology, RadiusZeroLeavesTheMaskAlone) {
  cv::Mat buffer;
  const cv::Mat mask = RandomMask({64, 48}, 3);
  cv::Mat ours = mask.clone();
  SquareOpen(0, &ours, &buffer);
  SquareClose(0, &ours, &buffer);
  EXPECT_EQ(cv::countNonZero(ours != mask), 0);
}

}  // namespace
}  // namespace handar
