// Faces and the hand's learned colour (vision/faces, vision/hand_colour): the cascade finds
// the face of a real photo where its label puts it and its skin leaves the mask; a "face"
// holding a hand's fingertips is that hand; a face is held in a sequence and then
// dropped; the colour table learns a hand's chrominance against a skin-coloured wall.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "vision/capsule.h"
#include "vision/faces.h"
#include "vision/hand_colour.h"
#include "vision/skin_segmenter.h"
#include "vision/ycbcr.h"

namespace handar {
namespace {

cv::Mat FacePhoto() {
  return cv::imread(std::string(HANDAR_TEST_DATA) + "/faces/dahlgren.jpg", cv::IMREAD_COLOR);
}
// The labelled face of tests/data/faces/README.md.
const cv::Rect kLabelledFace(63, 49, 110, 110);

// The default pyramid step (1.2) skips the scale of this photo's face: the finer one of
// the cascade's own examples finds it.
FaceParams Fine() {
  FaceParams params;
  params.scale_step = 1.1;
  return params;
}

double Overlap(const cv::Rect& a, const cv::Rect& b) {
  return static_cast<double>((a & b).area()) / (a | b).area();
}

TEST(Faces, FindsTheLabelledFaceOfAPhotoAndClearsItsSkin) {
  const cv::Mat photo = FacePhoto();
  ASSERT_FALSE(photo.empty());
  FaceExcluder faces(Fine());
  EXPECT_EQ(faces.Observe(photo, false, {}), 1);
  ASSERT_EQ(faces.faces().size(), 1u);
  EXPECT_GT(Overlap(faces.faces()[0], kLabelledFace), 0.5) << faces.faces()[0];
  cv::Mat mask(photo.size(), CV_8UC1, cv::Scalar(255));
  faces.Remove(&mask);
  const cv::Point centre = (kLabelledFace.tl() + kLabelledFace.br()) / 2;
  EXPECT_EQ(mask.at<uint8_t>(centre), 0);
  EXPECT_EQ(mask.at<uint8_t>(centre + cv::Point(0, kLabelledFace.height)), 0);  // the neck
  EXPECT_EQ(mask.at<uint8_t>(0, 0), 255);
  EXPECT_EQ(mask.at<uint8_t>(mask.rows - 1, mask.cols - 1), 255);
}

TEST(Faces, AFaceHoldingAHandsFingertipsIsThatHand) {
  const cv::Mat photo = FacePhoto();
  Hand hand;
  for (int i = 0; i < 3; ++i) {
    Fingertip tip;
    tip.position = cv::Point2f(90.0f + 25 * i, 90);
    hand.fingertips.push_back(tip);
  }
  FaceParams params = Fine();
  EXPECT_EQ(FaceExcluder(params).Observe(photo, false, {hand}), 0);
  params.hand_tips = 4;  // three tips are not enough then
  EXPECT_EQ(FaceExcluder(params).Observe(photo, false, {hand}), 1);
}

TEST(Faces, ASequenceHoldsAFaceForHoldFramesThenDropsIt) {
  const cv::Mat photo = FacePhoto();
  const cv::Mat blank(photo.size(), CV_8UC3, cv::Scalar(128, 128, 128));
  FaceParams params = Fine();
  params.every_frames = 1;
  params.hold_frames = 3;
  FaceExcluder faces(params);
  EXPECT_EQ(faces.Observe(photo, true, {}), 1);
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(faces.Observe(blank, true, {}), 1) << i;
  EXPECT_EQ(faces.Observe(blank, true, {}), 0);
  // Searched only every every_frames frames: a face that appears between searches waits.
  params.every_frames = 4;
  FaceExcluder sparse(params);
  EXPECT_EQ(sparse.Observe(blank, true, {}), 0);
  EXPECT_EQ(sparse.Observe(photo, true, {}), 0);
  sparse.Observe(photo, true, {});
  sparse.Observe(photo, true, {});
  EXPECT_EQ(sparse.Observe(photo, true, {}), 1);
}

TEST(Faces, OffFindsNothingAndAnOutOfRangeSettingIsAnError) {
  FaceParams params;
  params.enabled = false;
  EXPECT_EQ(FaceExcluder(params).Observe(FacePhoto(), false, {}), 0);
  params.enabled = true;
  params.grow_width = 0;
  EXPECT_THROW(FaceExcluder{params}, Error);
}

// A wall and a hand of two colours inside the skin box: the hand's core and the wall around.
TEST(HandColour, LearnsTheHandsChrominanceAgainstASkinColouredWall) {
  const cv::Scalar wall_bgr(150, 182, 226), hand_bgr(105, 140, 196);
  cv::Mat frame(480, 640, CV_8UC3, wall_bgr);
  Hand hand;
  hand.palm_center = {320, 300};
  hand.palm_radius = 50;
  hand.wrist_direction = {0, 1};
  for (int i = 0; i < 5; ++i) {
    Fingertip tip;
    tip.position = cv::Point2f(220.0f + 50 * i, 160);
    hand.fingertips.push_back(tip);
  }
  cv::Mat region(frame.size(), CV_8UC1, cv::Scalar(0));
  FillSkeleton(hand, {1.0, 0.2, 0.8, 4}, 1.0f, &region);
  frame.setTo(hand_bgr, region);
  const auto chroma = [](const cv::Scalar& c) {
    return cv::Point(ycbcr::Cb(static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2])),
                     ycbcr::Cr(static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2])));
  };
  const cv::Point wall = chroma(wall_bgr), skin = chroma(hand_bgr);
  // Both lie in the default skin box, so the box alone takes the wall for skin.
  const SkinParams box;
  for (const cv::Point& c : {wall, skin}) {
    EXPECT_TRUE(c.x >= box.cb_min && c.x <= box.cb_max && c.y >= box.cr_min && c.y <= box.cr_max);
  }
  HandColourParams params;
  params.enabled = true;
  HandColour colour(params, {box.cb_min, box.cb_max, box.cr_min, box.cr_max});
  EXPECT_FALSE(colour.learned());
  ASSERT_TRUE(colour.Learn(frame, hand, 1.0f, region, {0, 0}));
  EXPECT_TRUE(colour.learned());
  EXPECT_EQ(colour.table().at<uint8_t>(skin.x, skin.y), 255);
  EXPECT_EQ(colour.table().at<uint8_t>(wall.x, wall.y), 0);
  // Far from skin is never skin, whatever was learned.
  EXPECT_EQ(colour.table().at<uint8_t>(128, 128), 0);
  // Without a confirmed hand for forget_frames frames the model is dropped.
  for (int i = 0; i < params.forget_frames; ++i) colour.Tick();
  EXPECT_TRUE(colour.learned());
  colour.Tick();
  EXPECT_FALSE(colour.learned());
}

}  // namespace
}  // namespace handar
