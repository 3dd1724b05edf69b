// The still camera's background (vision/still_background): a skin-coloured wall that never
// moves is learned after learn_frames frames and leaves the skin mask, its shadow too; a
// hand of another colour over it stays; a camera that moves starts the model again; a
// hand held still keeps its pixels, the fingers the border cuts too; and through the hand-feature chain, a hand that moves
// in front of a learned skin-coloured wall is found alone with its five tips.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "synth/silhouette.h"
#include "vision/hand_features.h"
#include "vision/still_background.h"

namespace handar {
namespace {

const cv::Scalar kWall(150, 182, 226);  // BGR inside the skin box
const cv::Scalar kSkin(105, 140, 196);

// A skin-coloured wall with orange stripes (so that a shifted view differs) and noise.
cv::Mat Wall(int shift_px, uint64_t seed) {
  cv::Mat wall(480, 640, CV_8UC3, kWall);
  for (int x = 0; x < wall.cols; x += 40)
    cv::rectangle(wall, cv::Rect(x + shift_px, 0, 20, wall.rows), cv::Scalar(60, 120, 200),
                  cv::FILLED);
  cv::Mat noise(wall.size(), CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 2.0);
  cv::Mat out;
  wall.convertTo(out, CV_16SC3);
  out += noise;
  out.convertTo(out, CV_8UC3);
  return out;
}

// Observe, Remove from an all-skin mask, Learn without hands: pixels removed.
int Step(StillBackground* background, const cv::Mat& frame, cv::Mat* mask = nullptr) {
  cv::Mat local(frame.size(), CV_8UC1, cv::Scalar(255));
  cv::Mat* m = mask ? mask : &local;
  if (mask) m->create(frame.size(), CV_8UC1), m->setTo(255);
  background->Observe(frame);
  const int removed = background->Remove(m);
  background->BeginProtect();
  background->Learn();
  return removed;
}

TEST(StillBackground, AWallThatNeverMovesIsLearnedAfterLearnFrames) {
  StillBackgroundParams params;
  params.learn_frames = 3;
  StillBackground background(params);
  const double area = 640.0 * 480.0;
  for (int i = 0; i < params.learn_frames; ++i)
    EXPECT_EQ(Step(&background, Wall(0, 1 + i)), 0) << "frame " << i;
  // From the frame after learn_frames frames of the same colour: the wall is background.
  EXPECT_GT(Step(&background, Wall(0, 10)), 0.99 * area);
  EXPECT_GT(Step(&background, Wall(0, 11)), 0.99 * area);
}

TEST(StillBackground, AHandOverTheWallAndItsShadowAreToldApart) {
  StillBackground background(StillBackgroundParams{});
  for (int i = 0; i < 6; ++i) Step(&background, Wall(0, 1 + i));
  cv::Mat frame = Wall(0, 20);
  const cv::Rect hand(100, 100, 120, 160), shadow(400, 100, 120, 160);
  frame(hand).setTo(kSkin);  // in the skin box, but not the wall's colour
  cv::Mat dark;
  frame(shadow).convertTo(dark, -1, 0.7);  // the same surface with 70 % of its light
  dark.copyTo(frame(shadow));
  cv::Mat mask;
  Step(&background, frame, &mask);
  EXPECT_EQ(cv::countNonZero(mask(hand)), hand.area());
  EXPECT_LT(cv::countNonZero(mask(shadow)), 0.01 * shadow.area());
  EXPECT_LT(cv::countNonZero(mask), hand.area() + 0.01 * 640 * 480);

  StillBackgroundParams no_shadow;
  no_shadow.shadow_luma_min = 1;
  StillBackground plain(no_shadow);
  for (int i = 0; i < 6; ++i) Step(&plain, Wall(0, 1 + i));
  Step(&plain, frame, &mask);
  EXPECT_GT(cv::countNonZero(mask(shadow)), 0.99 * shadow.area());
}

TEST(StillBackground, ACameraThatMovesStartsTheModelAgain) {
  StillBackground background(StillBackgroundParams{});
  for (int i = 0; i < background.params().learn_frames; ++i) Step(&background, Wall(0, 1 + i));
  ASSERT_GT(Step(&background, Wall(0, 7)), 0);
  // The view shifts by half a stripe period: most learned pixels change at once.
  EXPECT_EQ(Step(&background, Wall(20, 8)), 0);
  EXPECT_EQ(cv::countNonZero(background.age() >= background.params().learn_frames), 0);
  // The new view is learned in its turn.
  const int n = background.params().learn_frames;
  for (int i = 0; i < n - 1; ++i) Step(&background, Wall(20, 9 + i));
  EXPECT_GT(Step(&background, Wall(20, 30)), 0.99 * 640 * 480);
}

TEST(StillBackground, APixelCoveredLongerThanForgetFramesIsLearnedAgain) {
  StillBackgroundParams params;
  params.forget_frames = 5;
  StillBackground background(params);
  for (int i = 0; i < 6; ++i) Step(&background, Wall(0, 1 + i));
  const cv::Rect box(300, 200, 40, 40);
  cv::Mat mask;
  for (int i = 0; i < 12; ++i) {
    cv::Mat frame = Wall(0, 30 + i);
    frame(box).setTo(cv::Scalar(40, 200, 40));  // something put down on the table
    Step(&background, frame, &mask);
    // Kept while it is new; after forget_frames + learn_frames frames it is the table.
    const bool learned_again = i >= params.forget_frames + params.learn_frames;
    EXPECT_EQ(cv::countNonZero(mask(box)) == 0, learned_again) << "frame " << i;
  }
}

struct HandScene {
  cv::Mat frame;
  SilhouetteTruth truth;
};

// An open right hand at `palm_x` over `background`.
HandScene HandOver(const cv::Mat& background, double palm_x, uint64_t seed) {
  SilhouetteSpec spec;
  spec.palm_radius = 480 / 9.0;
  spec.palm_center = {palm_x, 480 * 0.62};
  spec.rotation_deg = 12;
  cv::Mat mask;
  HandScene scene;
  scene.truth = DrawHandSilhouette(spec, &mask);
  scene.frame = PaintSkin(mask, background, kSkin, 3.0, seed);
  return scene;
}

void ExpectTheHandAlone(const std::vector<Hand>& hands, const SilhouetteTruth& truth) {
  ASSERT_EQ(hands.size(), 1u);
  EXPECT_LT(hands[0].area, 0.2 * 640 * 480);
  EXPECT_LT(cv::norm(cv::Point2d(hands[0].palm_center) - truth.palm_center), 8.0);
  ASSERT_EQ(hands[0].fingertips.size(), 5u);
  for (const cv::Point2d& tip : truth.fingertips) {
    double nearest = 1e9;
    for (const Fingertip& found : hands[0].fingertips)
      nearest = std::min(nearest, cv::norm(cv::Point2d(found.position) - tip));
    EXPECT_LT(nearest, 4.0);
  }
}

TEST(StillBackground, AHandMovingInFrontOfALearnedSkinColouredWallIsFoundAlone) {
  // A skin-coloured wall fills the left 60 % of a grey frame; the hand comes in from the
  // right, 8 px a frame, until its palm is in front of the wall. The edge cut is off:
  // only the background model can tell the hand from the wall.
  cv::Mat room(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  room(cv::Rect(0, 0, 384, 480)) = kWall;
  HandFeatureParams params;
  params.skin.edge_cut_area = 1;
  HandFeatureExtractor extractor(params);
  std::vector<Hand> hands;
  HandScene scene;
  for (int i = 0; i <= 20; ++i) {
    scene = HandOver(room, 520 - 8 * i, 1 + i);
    extractor.Process(scene.frame, &hands, /*sequence=*/true);
  }
  ASSERT_LT(scene.truth.palm_center.x, 384 - 20);  // the palm is in front of the wall
  ExpectTheHandAlone(hands, scene.truth);

  // The same frame as an unrelated image: hand and wall are one region.
  extractor.Process(scene.frame, &hands, /*sequence=*/false);
  ASSERT_FALSE(hands.empty());
  EXPECT_GT(hands[0].area, 0.6 * 640 * 480);
}

TEST(StillBackground, AHandHeldStillKeepsItsPixels) {
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  for (const bool protect : {true, false}) {
    HandFeatureParams params;
    if (!protect) params.background.protect_palm = 0;
    HandFeatureExtractor extractor(params);
    std::vector<Hand> hands;
    HandScene scene;
    for (int i = 0; i < 20; ++i) {
      scene = HandOver(grey, 320, 100 + i);  // the same hand, new noise each frame
      extractor.Process(scene.frame, &hands, true);
    }
    if (protect) {
      ExpectTheHandAlone(hands, scene.truth);
    } else {
      // Unprotected, a hand that never moves is learned as background like a wall.
      EXPECT_TRUE(hands.empty() || hands[0].area < 0.5 * M_PI * std::pow(480 / 9.0, 2));
    }
  }
}

TEST(StillBackground, AStillHandWhoseFingersLeaveTheFrameKeepsThem) {
  // A hand near the camera held still from the first frame, fingers up and three of them
  // cut by the top border: two tips in view and three cut fingers protect it at the start,
  // and the cut fingers' capsules keep the skin beyond the palm disc from being learned.
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  SilhouetteSpec spec;
  spec.palm_radius = 90;
  spec.palm_center = {320, 230};
  cv::Mat mask;
  const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
  int cut = 0;
  for (const cv::Point2d& tip : truth.fingertips) cut += tip.y < 0;
  ASSERT_GE(cut, 2);  // the scene is the one described
  // The skin more than 2.2 palm radii above the palm centre: fingers beyond the palm disc.
  cv::Mat fingers = mask.clone();
  const int above = cvRound(spec.palm_center.y - 2.2 * spec.palm_radius);
  fingers(cv::Rect(0, above, 640, 480 - above)) = 0;
  const int finger_pixels = cv::countNonZero(fingers);
  ASSERT_GT(finger_pixels, 2000);
  HandFeatureExtractor extractor{HandFeatureParams{}};
  std::vector<Hand> hands;
  for (int i = 0; i < 20; ++i)
    extractor.Process(PaintSkin(mask, grey, kSkin, 3.0, 200 + i), &hands, /*sequence=*/true);
  ASSERT_EQ(hands.size(), 1u);
  EXPECT_EQ(hands[0].cut_fingers, cut);
  cv::Mat kept;
  cv::bitwise_and(extractor.mask(), fingers, kept);
  EXPECT_GT(cv::countNonZero(kept), 0.95 * finger_pixels);
}

}  // namespace
}  // namespace handar
