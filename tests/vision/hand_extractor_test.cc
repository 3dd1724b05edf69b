// HandExtractor's own region fill, shrink and core mask against the OpenCV calls they
// replace: the filled region equals cv::fillPoly of the hand's contour, the shrunk region
// equals cv::resize(INTER_AREA) and threshold of the inside padded to whole cells, its
// distances equal cv::distanceTransform's, and the core mask equals the compare / resize
// (INTER_NEAREST) / copyMakeBorder chain, on random masks with large regions, holes and
// regions touching the border. And HandFeatureExtractor::Depth, the region's depth in the
// input image's pixels, against a skin-coloured disc's known radius.
#include "vision/hand_extractor.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vision/hand_features.h"
#include "vision/random_mask.h"

namespace handar {
namespace {

cv::Mat ExpectedRegion(const Hand& hand) {
  const cv::Rect box = hand.bbox;
  cv::Mat region(box.height + 2, box.width + 2, CV_8UC1, cv::Scalar(0));
  const cv::Point* points = hand.contour.data();
  const int count = static_cast<int>(hand.contour.size());
  cv::fillPoly(region, &points, &count, 1, 255, cv::LINE_8, 0, cv::Point(1 - box.x, 1 - box.y));
  return region;
}

cv::Mat ExpectedDistanceSource(const cv::Mat& region, int shrink) {
  if (shrink == 1) return region;
  const cv::Mat inside = region(cv::Rect(1, 1, region.cols - 2, region.rows - 2));
  const int cols = (inside.cols + shrink - 1) / shrink, rows = (inside.rows + shrink - 1) / shrink;
  cv::Mat padded;
  cv::copyMakeBorder(inside, padded, 0, rows * shrink - inside.rows, 0, cols * shrink - inside.cols,
                     cv::BORDER_CONSTANT, 0);
  cv::Mat small, out;
  cv::resize(padded, small, {cols, rows}, 0, 0, cv::INTER_AREA);
  cv::threshold(small, small, 127, 255, cv::THRESH_BINARY);
  cv::copyMakeBorder(small, out, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  return out;
}

cv::Mat ExpectedCore(const cv::Mat& distance, const cv::Mat& region, int shrink, float limit) {
  cv::Mat core;
  cv::compare(distance, limit, core, cv::CMP_GT);
  if (shrink == 1) return core;
  const cv::Mat inside = core(cv::Rect(1, 1, core.cols - 2, core.rows - 2)).clone();
  cv::resize(inside, core, cv::Size(inside.cols * shrink, inside.rows * shrink), 0, 0,
             cv::INTER_NEAREST);
  core = core(cv::Rect(0, 0, region.cols - 2, region.rows - 2)).clone();
  cv::copyMakeBorder(core, core, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  return core;
}

int Differences(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return -1;
  cv::Mat diff;
  cv::compare(a, b, diff, cv::CMP_NE);
  return cv::countNonZero(diff.reshape(1));
}

void CheckHands(const cv::Mat& mask, HandExtractor* extractor, std::vector<Hand>* hands,
                int* checked) {
  extractor->Process(mask, hands);
  for (int k = 0; k < static_cast<int>(hands->size()); ++k) {
    const Hand& hand = (*hands)[k];
    const cv::Mat region = ExpectedRegion(hand);
    EXPECT_EQ(Differences(extractor->region(k), region), 0) << "region of hand " << k;
    const int shrink = extractor->distance_shrink(k);
    cv::Mat distance;
    cv::distanceTransform(ExpectedDistanceSource(region, shrink), distance, cv::DIST_L2,
                          cv::DIST_MASK_5, CV_32F);
    EXPECT_EQ(Differences(extractor->distance(k), distance), 0) << "distances of hand " << k;
    cv::Mat core;
    extractor->CoreMask(k, 0.5, hand.palm_radius, &core);
    EXPECT_EQ(
        Differences(core, ExpectedCore(distance, region, shrink, 0.5f * hand.palm_radius / shrink)),
        0)
        << "core of hand " << k;
    ++*checked;
  }
}

TEST(HandExtractor, RegionDistancesAndCoreMatchOpenCv) {
  HandExtractorParams params;
  params.min_area_fraction = 0.0005;
  for (const int max_side : {128, 40, 16}) {  // shrink 1 to 10
    params.distance_max_side = max_side;
    HandExtractor extractor(params);
    std::vector<Hand> hands;
    int checked = 0;
    for (int seed = 0; seed < 8; ++seed) {
      SCOPED_TRACE(testing::Message() << "max side " << max_side << " seed " << seed);
      CheckHands(RandomMask({320, 240}, 300 + seed, 5 + seed, seed), &extractor, &hands, &checked);
    }
    for (const cv::Mat& mask : EdgeCaseMasks()) CheckHands(mask, &extractor, &hands, &checked);
    EXPECT_GT(checked, 20);
  }
}

TEST(HandExtractor, EmptyMaskGivesNoHands) {
  HandExtractor extractor(HandExtractorParams{});
  std::vector<Hand> hands(2);
  extractor.Process(cv::Mat::zeros(48, 64, CV_8UC1), &hands);
  EXPECT_TRUE(hands.empty());
}

// The region's depth looked up in input pixels: a disc's centre lies its radius deep, a
// point half way out half of it, a point outside none; on a frame the distance transform
// takes whole (radius 60), one it shrinks 3 times (radius 150) and a thumbnail the colour
// chain upsamples twice (radius 15 on 160x120).
TEST(HandFeatureExtractor, RegionDepthIsTheDistanceToTheRegionsEdge) {
  struct Case {
    cv::Size size;
    cv::Point2f centre;
    float radius;
  };
  for (const Case& c : {Case{{640, 480}, {300, 220}, 60}, Case{{640, 480}, {320, 240}, 150},
                        Case{{160, 120}, {70, 60}, 15}}) {
    SCOPED_TRACE(testing::Message() << c.size << " radius " << c.radius);
    cv::Mat bgr(c.size, CV_8UC3, cv::Scalar(200, 60, 40));  // blue: no skin
    cv::circle(bgr, c.centre, cvRound(c.radius), cv::Scalar(105, 140, 196), cv::FILLED);
    HandFeatureParams params;
    params.faces.enabled = false;
    HandFeatureExtractor extractor(params);
    std::vector<Hand> hands;
    extractor.Process(bgr, &hands);
    ASSERT_EQ(hands.size(), 1u);
    const RegionDepth depth = extractor.Depth(0);
    const float tolerance = std::max(2.0f, 1.5f * depth.cell);  // a shrunk grid: a cell and a half
    EXPECT_NEAR(depth.At(hands[0].palm_center), hands[0].palm_radius, 0.5f);
    EXPECT_NEAR(depth.At(c.centre), c.radius, tolerance);
    EXPECT_NEAR(depth.At(c.centre + cv::Point2f(c.radius / 2, 0)), c.radius / 2, tolerance);
    EXPECT_NEAR(depth.At(c.centre - cv::Point2f(0, c.radius / 2)), c.radius / 2, tolerance);
    EXPECT_EQ(depth.At(c.centre + cv::Point2f(c.radius + 2 * tolerance, 0)), 0.0f);
    EXPECT_EQ(depth.At({-50, -50}), 0.0f);
  }
  EXPECT_EQ(RegionDepth{}.At({10, 10}), 0.0f);
}

}  // namespace
}  // namespace handar
