// The edge cut of the hand-feature chain (skin.edge_cut_area): a hand painted in front of
// a skin-coloured wall, brighter than the hand, on a synthetic silhouette whose fingertips
// are known exactly. Without the cut, hand and wall are one region that fills most of the
// frame; with it, the hand is found alone with its five tips where they are drawn. A wall
// too faint for the cut is cut again with fainter edges (skin.edge_recut_scale).
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "synth/silhouette.h"
#include "vision/hand_features.h"

namespace handar {
namespace {

struct WallScene {
  cv::Mat frame;
  SilhouetteTruth truth;
};

// An open right hand whose palm overlaps the wall's edge; the wall (the left 60 % of a
// grey frame) is in the skin box, by default about 40 grey levels brighter than the hand.
WallScene HandBeforeAWall(cv::Scalar wall_bgr = cv::Scalar(150, 182, 226)) {
  SilhouetteSpec spec;
  spec.palm_radius = 480 / 9.0;
  spec.palm_center = {640 * 0.55, 480 * 0.62};
  spec.rotation_deg = 12;
  cv::Mat mask;
  WallScene scene;
  scene.truth = DrawHandSilhouette(spec, &mask);
  cv::Mat background(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  background(cv::Rect(0, 0, 384, 480)) = wall_bgr;
  scene.frame = PaintSkin(mask, background, cv::Scalar(105, 140, 196), 3.0, 5);
  return scene;
}

// Each true fingertip has a found one within 4 px.
void ExpectTipsAt(const Hand& hand, const SilhouetteTruth& truth) {
  for (const cv::Point2d& tip : truth.fingertips) {
    double nearest = 1e9;
    for (const Fingertip& found : hand.fingertips)
      nearest = std::min(nearest, cv::norm(cv::Point2d(found.position) - tip));
    EXPECT_LT(nearest, 4.0) << tip;
  }
}

TEST(EdgeCut, AHandBeforeASkinColouredWallIsFoundAloneWithItsTips) {
  const WallScene scene = HandBeforeAWall();
  const double frame_area = 640.0 * 480.0;

  HandFeatureParams off;
  off.skin.edge_cut_area = 1;
  HandFeatureExtractor joined(off);
  std::vector<Hand> hands;
  joined.Process(scene.frame, &hands);
  ASSERT_FALSE(hands.empty());
  EXPECT_GT(hands[0].area, 0.6 * frame_area);  // the wall and the hand in one region

  HandFeatureParams on;
  on.skin.edge_cut_area = 0.35;
  HandFeatureExtractor cut(on);
  cut.Process(scene.frame, &hands);
  ASSERT_EQ(hands.size(), 1u);  // the wall, still larger than the gate, is dropped
  const Hand& hand = hands[0];
  EXPECT_LT(hand.area, 0.2 * frame_area);
  EXPECT_LT(cv::norm(cv::Point2d(hand.palm_center) - scene.truth.palm_center), 8.0);
  ASSERT_EQ(hand.fingertips.size(), 5u);
  ExpectTipsAt(hand, scene.truth);
}

TEST(EdgeCut, AHandBeforeAFaintWallIsCutAgainWithFainterEdges) {
  // The wall only about 14 grey levels brighter than the hand: the cut's Canny thresholds
  // keep too little of the outline between them, the region stays larger than the drop
  // gate and, without the second cut, is dropped with the hand in it. Cut again alone with
  // the thresholds halved, the hand is found alone with its five tips.
  const WallScene scene = HandBeforeAWall(cv::Scalar(121, 155, 207));
  const double frame_area = 640.0 * 480.0;
  const auto run = [&](double recut_scale, std::vector<Hand>* hands) {
    HandFeatureParams params;
    params.skin.edge_recut_scale = recut_scale;
    HandFeatureExtractor extractor(params);
    extractor.Process(scene.frame, hands);
  };
  std::vector<Hand> hands;
  run(0, &hands);
  for (const Hand& hand : hands)  // no hand near the true palm
    EXPECT_GT(cv::norm(cv::Point2d(hand.palm_center) - scene.truth.palm_center), 30.0);

  run(0.5, &hands);
  ASSERT_EQ(hands.size(), 1u);
  const Hand& hand = hands[0];
  EXPECT_LT(hand.area, 0.2 * frame_area);
  EXPECT_LT(cv::norm(cv::Point2d(hand.palm_center) - scene.truth.palm_center), 8.0);
  ASSERT_EQ(hand.fingertips.size(), 5u);
  ExpectTipsAt(hand, scene.truth);
}

TEST(EdgeCut, AHandAloneIsNotCut) {
  // The same hand over the grey frame only: the largest region is under the gate, and the
  // mask is the one without the cut, pixel for pixel.
  SilhouetteSpec spec;
  spec.palm_radius = 480 / 9.0;
  spec.palm_center = {640 * 0.55, 480 * 0.62};
  cv::Mat mask;
  DrawHandSilhouette(spec, &mask);
  const cv::Mat frame = PaintSkin(mask, cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)),
                                  cv::Scalar(105, 140, 196), 3.0, 5);
  HandFeatureParams off, on;
  off.skin.edge_cut_area = 1;
  on.skin.edge_cut_area = 0.35;
  HandFeatureExtractor plain(off), gated(on);
  std::vector<Hand> a, b;
  plain.Process(frame, &a);
  gated.Process(frame, &b);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(cv::countNonZero(plain.mask() != gated.mask()), 0);
  EXPECT_EQ(a[0].fingertips.size(), b[0].fingertips.size());
}

TEST(EdgeCut, AKnownHandIsCutFromAPatchThatJoinsItInASequence) {
  // A hand seen alone for five frames; then a skin-coloured patch, brighter than the hand
  // and far too small for the size gate, touches its palm. The region that holds the known
  // hand's palm grew: it is cut, and the hand keeps its area and its five tips. Without the
  // memory the patch stays joined to it.
  SilhouetteSpec spec;
  spec.palm_radius = 480 / 9.0;
  spec.palm_center = {640 * 0.5, 480 * 0.62};
  cv::Mat mask;
  const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
  const cv::Scalar skin(105, 140, 196);
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::Mat patched = grey.clone();
  const cv::Rect patch(cvRound(spec.palm_center.x + 0.7 * spec.palm_radius),
                       cvRound(spec.palm_center.y - 0.2 * spec.palm_radius), 120, 90);
  patched(patch) = cv::Scalar(150, 182, 226);
  ASSERT_LT(patch.area() + cv::countNonZero(mask), 0.15 * 640 * 480);  // under the size gate

  const auto run = [&](int memory_frames, std::vector<Hand>* hands) {
    HandFeatureParams params;
    params.background.enabled = false;
    params.faces.enabled = false;
    params.skin.edge_memory_frames = memory_frames;
    HandFeatureExtractor extractor(params);
    for (int i = 0; i < 10; ++i)
      extractor.Process(PaintSkin(mask, i < 5 ? grey : patched, skin, 3.0, 40 + i), hands,
                        /*sequence=*/true);
  };
  const double alone = cv::countNonZero(mask);
  std::vector<Hand> hands;
  run(0, &hands);
  ASSERT_FALSE(hands.empty());
  EXPECT_GT(hands[0].area, alone + 0.5 * patch.area());  // joined

  run(15, &hands);
  ASSERT_FALSE(hands.empty());
  const Hand& hand = hands[0];
  EXPECT_NEAR(hand.area, alone, 0.1 * alone);
  ASSERT_EQ(hand.fingertips.size(), 5u);
  ExpectTipsAt(hand, truth);
}

TEST(EdgeCut, AKnownHandThatGrowsAloneKeepsItsFingers) {
  // A hand alone that comes nearer the camera: its region grows a little every frame, so
  // the known hand's region is cut. Dark creases at the roots of the index and middle
  // fingers part three fingers from the palm there; the palm's piece still has most of the
  // hand's area but fewer fingers than the region had, so the cut is undone and every
  // frame keeps all five tips. Keeping every cut that leaves edge_memory_keep of the area
  // (edge_memory_joined 1) loses the fingers in some frames.
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Scalar skin(105, 140, 196);
  const auto frame = [&](int i, SilhouetteTruth* truth) {
    SilhouetteSpec spec;
    spec.palm_radius = 480 / 10.0 * std::pow(1.02, i);
    spec.palm_center = {640 * 0.5, 480 * 0.62};
    cv::Mat mask;
    *truth = DrawHandSilhouette(spec, &mask);
    cv::Mat painted = PaintSkin(mask, grey, skin, 3.0, 60 + i);
    cv::Mat crease = cv::Mat::zeros(mask.size(), CV_8UC1);
    for (int f = 1; f <= 2; ++f) {
      const cv::Point2d along = truth->fingertips[f] - truth->palm_center;
      const cv::Point2d d = along / cv::norm(along), across(-d.y, d.x);
      const cv::Point2d root = truth->palm_center + 1.15 * spec.palm_radius * d;
      cv::line(crease, root - 0.4 * spec.palm_radius * across,
               root + 0.4 * spec.palm_radius * across, cv::Scalar(255), 5);
    }
    painted.setTo(skin * 0.7, crease & mask);
    return painted;
  };
  // The frames whose largest hand shows five tips; `hands` and `truth` of the last one.
  const auto run = [&](double joined, std::vector<Hand>* hands, SilhouetteTruth* truth) {
    HandFeatureParams params;
    params.background.enabled = false;
    params.faces.enabled = false;
    params.skin.edge_memory_frames = 15;
    params.skin.edge_memory_joined = joined;
    HandFeatureExtractor extractor(params);
    int whole = 0;
    for (int i = 0; i < 8; ++i) {
      extractor.Process(frame(i, truth), hands, /*sequence=*/true);
      whole += !hands->empty() && hands->front().fingertips.size() == 5;
    }
    return whole;
  };
  std::vector<Hand> hands;
  SilhouetteTruth truth;
  EXPECT_LE(run(1.0, &hands, &truth), 6);  // cut along the creases

  EXPECT_EQ(run(HandFeatureParams().skin.edge_memory_joined, &hands, &truth), 8);
  ASSERT_FALSE(hands.empty());
  ASSERT_EQ(hands[0].fingertips.size(), 5u);
  ExpectTipsAt(hands[0], truth);
}

}  // namespace
}  // namespace handar
