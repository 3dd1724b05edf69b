// Real hands over real rooms (synth/hand_composite): a hand on a plain wall cuts out along
// its outline, and the pasted hand lands where its mask says, with the photo around it.
#include "synth/hand_composite.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/paths.h"
#include "synth/background_pool.h"

namespace handar {
namespace {

// A drawn "hand" on a grey wall with a soft shadow beside it: a palm disc, a finger, a
// forearm to the bottom edge; a two-pixel fleck of wall inside the palm and a ring
// closed by the finger (a hole of 12x12) that must stay open.
struct DrawnHand {
  cv::Mat bgr, truth;
};

DrawnHand Draw() {
  DrawnHand d;
  d.bgr = cv::Mat(100, 100, CV_8UC3, cv::Scalar(182, 184, 186));
  cv::circle(d.bgr, {82, 30}, 12, cv::Scalar(120, 122, 124), -1);  // a shadow on the wall
  d.truth = cv::Mat(100, 100, CV_8U, cv::Scalar(0));
  cv::circle(d.truth, {50, 55}, 18, 255, -1);
  cv::rectangle(d.truth, cv::Rect(42, 60, 18, 40), 255, -1);
  cv::rectangle(d.truth, cv::Rect(46, 15, 7, 25), 255, -1);
  cv::rectangle(d.truth, cv::Rect(25, 20, 22, 22), 255, -1);
  cv::rectangle(d.truth, cv::Rect(30, 25, 12, 12), 0, -1);  // the ring's opening
  d.bgr.setTo(cv::Scalar(120, 140, 200), d.truth);            // skin, BGR
  d.bgr(cv::Rect(50, 55, 2, 1)).setTo(cv::Scalar(182, 184, 186));
  return d;
}

int Differing(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::compare(a, b, diff, cv::CMP_NE);
  return cv::countNonZero(diff);
}

TEST(HandCutout, AHandOnAPlainWallCutsOutAlongItsOutlineWithItsRingOpen) {
  const DrawnHand d = Draw();
  const cv::Mat mask = CutOutHandMask(d.bgr);
  // The shadow is grey (no chrominance), the fleck is filled, the ring stays open.
  EXPECT_LE(Differing(mask, d.truth), 12);
  EXPECT_EQ(mask.at<uint8_t>(30, 82), 0);   // shadow
  EXPECT_EQ(mask.at<uint8_t>(55, 50), 255);  // fleck
  EXPECT_EQ(mask.at<uint8_t>(30, 35), 0);   // ring
  // Nothing that reaches the bottom edge: no hand.
  cv::Mat floating(100, 100, CV_8UC3, cv::Scalar(182, 184, 186));
  cv::circle(floating, {50, 40}, 20, cv::Scalar(120, 140, 200), -1);
  EXPECT_EQ(cv::countNonZero(CutOutHandMask(floating)), 0);
}

TEST(HandCutout, TheSignDigitPhotosAllCutOutWithTheirDigitsFingerCounts) {
  const std::vector<HandCutout> hands = LoadSignDigitHands(DataPath("tests/data/sign-digits"));
  ASSERT_EQ(hands.size(), 312u);
  std::array<int, 6> by_fingers{};
  for (const HandCutout& hand : hands) {
    ASSERT_GE(hand.fingers, 0);
    ASSERT_LE(hand.fingers, 5);
    ++by_fingers[hand.fingers];
    const double share = cv::countNonZero(hand.mask) / static_cast<double>(hand.mask.total());
    EXPECT_GT(share, 0.08) << hand.name;
    EXPECT_LT(share, 0.6) << hand.name;
    EXPECT_LT(hand.arm_left, hand.arm_right) << hand.name;
  }
  // Digits 6-9 hold out three fingers each.
  EXPECT_EQ(by_fingers[3], 156);
  EXPECT_THROW(LoadSignDigitHands(DataPath("assets/backgrounds")), Error);
}

TEST(HandComposite, ThePastedHandLandsWhereItsMaskSaysOverThePhoto) {
  const DrawnHand d = Draw();
  HandCutout hand;
  hand.bgr = d.bgr;
  hand.mask = CutOutHandMask(d.bgr);
  hand.fingers = 2;
  hand.arm_left = 42, hand.arm_right = 59;
  // A photo of two flat halves, so the view's crop and mirroring show in the frame.
  cv::Mat photo(300, 400, CV_8UC3, cv::Scalar(40, 160, 40));
  photo(cv::Rect(200, 0, 200, 300)).setTo(cv::Scalar(160, 40, 40));
  const CompositeParams params;
  const std::vector<cv::Rect> faces = {cv::Rect(150, 100, 100, 100), cv::Rect(-90, 0, 100, 50)};
  int mirrored = 0, carried_faces = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const HandComposite c = ComposeHand(hand, photo, faces, params, seed);
    ASSERT_EQ(c.bgr.size(), params.frame);
    EXPECT_EQ(c.fingers, 2);
    mirrored += c.mirrored;
    // Same seed, same frame.
    EXPECT_EQ(Differing(c.mask, ComposeHand(hand, photo, faces, params, seed).mask), 0);
    // The hand is 45-80 % of the frame tall and its forearm leaves the bottom edge.
    std::vector<cv::Point> points;
    cv::findNonZero(c.mask, points);
    const cv::Rect box = cv::boundingRect(points);
    EXPECT_EQ(box.br().y, params.frame.height) << seed;
    EXPECT_GE(box.height, 0.4 * params.frame.height) << seed;
    EXPECT_LE(box.height, 0.85 * params.frame.height) << seed;
    EXPECT_GT(cv::countNonZero(c.mask.row(params.frame.height - 1)), 20) << seed;
    // Inside the mask the skin (times a gain in 0.6-1.3), outside the photo's two colours.
    cv::Mat core, rim;
    cv::erode(c.mask, core, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)));
    cv::dilate(c.mask, rim, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)));
    const cv::Scalar skin = cv::mean(c.bgr, core);
    EXPECT_NEAR(skin[0] / skin[2], 120.0 / 200, 0.03) << seed;
    EXPECT_GE(skin[2], 0.6 * 200 - 2) << seed;
    EXPECT_LE(skin[2], 255) << seed;
    for (int y = 0; y < c.bgr.rows; y += 7)
      for (int x = 0; x < c.bgr.cols; x += 7) {
        if (rim.at<uint8_t>(y, x)) continue;
        ASSERT_EQ(c.bgr.at<cv::Vec3b>(y, x)[2], 40) << seed << " at " << x << "," << y;
      }
    // A face in the photo's view is carried along; the one mostly off the photo never.
    ASSERT_LE(c.faces.size(), 1u);
    carried_faces += static_cast<int>(c.faces.size());
  }
  EXPECT_GT(carried_faces, 0);
  EXPECT_GT(mirrored, 0);
  EXPECT_LT(mirrored, 8);
}

}  // namespace
}  // namespace handar
