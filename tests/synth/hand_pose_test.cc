// The named-pose library and the hand frame of the bundled rigged hands: axes as the
// contract defines them, flexion toward the palm, spread toward the thumb, and which
// fingers each named pose holds out.
#include "synth/hand_pose.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"

namespace handar {
namespace {

class HandPose : public ::testing::TestWithParam<HandSide> {
 protected:
  void SetUp() override {
    model_ = LoadGltf(HandModelPath(GetParam()));
    rig_ = std::make_unique<HandRig>(model_, GetParam());
  }
  std::array<cv::Point3d, 5> Tips(const std::string& pose) const {
    return rig_->Fingertips(FindNamedPose(pose).shape);
  }
  // Thumb side along hand x: −1 for a left hand (palm toward the viewer, fingers up, its
  // thumb is on the viewer's left), +1 for a right hand.
  double ThumbSign() const { return GetParam() == HandSide::kLeft ? -1 : 1; }

  GltfModel model_;
  std::unique_ptr<HandRig> rig_;
};

TEST_P(HandPose, FrameAxesFollowTheContract) {
  const std::array<cv::Point3d, 5> tips = Tips("outstretched");
  // y points at the middle finger's knuckle; its tip lies far up the y axis.
  const std::vector<std::string>& names = rig_->JointNames();
  const size_t knuckle = static_cast<size_t>(
      std::find(names.begin(), names.end(), "middle-finger-phalanx-proximal") - names.begin());
  const cv::Point3d k = rig_->Joints(FindNamedPose("outstretched").shape)[knuckle];
  EXPECT_NEAR(k.x, 0, 1e-4);     // float rig: 1e-4 mm
  EXPECT_LT(std::abs(k.z), 15);  // near the palm plane (wrist, index and little knuckles)
  EXPECT_GT(k.y, 20);
  EXPECT_GT(tips[2].y, 90);
  EXPECT_LT(std::abs(tips[2].x), 30);
  // The thumb on its side of x, the little finger on the other.
  EXPECT_GT(ThumbSign() * tips[0].x, 30);
  EXPECT_LT(ThumbSign() * tips[4].x, -20);
  // A flat hand: the finger tips close to the palm plane; the thumb rests in front of it.
  for (size_t f = 1; f < 5; ++f) EXPECT_LT(std::abs(tips[f].z), 20) << tips[f];
  EXPECT_GT(tips[0].z, 20);
  // The frame's origin is the palm centre: between the wrist and the knuckles.
  const cv::Point3d wrist = rig_->wrist();
  EXPECT_LT(wrist.y, -25);
  EXPECT_GT(wrist.y, -80);
}

TEST_P(HandPose, CurlingMovesTowardThePalmSide) {
  HandShape shape = FindNamedPose("outstretched").shape;
  const cv::Point3d straight = rig_->Fingertips(shape)[1];
  shape.fingers[1].flexion_deg = {60, 60, 30};
  const cv::Point3d curled = rig_->Fingertips(shape)[1];
  EXPECT_GT(curled.z, straight.z + 40) << straight << " " << curled;
  EXPECT_LT(curled.y, straight.y - 40);
}

TEST_P(HandPose, FlexionBendsEachJointAboutItsOwnAxis) {
  // Bending only the distal joint by 90 degrees keeps the three proximal joints where
  // they were and turns the last bone by 90 degrees.
  HandShape shape = FindNamedPose("outstretched").shape;
  const std::vector<cv::Point3d> rest = rig_->Joints(shape);
  shape.fingers[2].flexion_deg = {0, 0, 90};
  const std::vector<cv::Point3d> bent = rig_->Joints(shape);
  const std::vector<std::string>& names = rig_->JointNames();
  const auto index = [&](const std::string& name) {
    return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const size_t distal = index("middle-finger-phalanx-distal");
  const size_t tip = index("middle-finger-tip");
  const size_t intermediate = index("middle-finger-phalanx-intermediate");
  EXPECT_LT(cv::norm(bent[distal] - rest[distal]), 1e-4);
  EXPECT_LT(cv::norm(bent[intermediate] - rest[intermediate]), 1e-4);
  const cv::Point3d before = rest[tip] - rest[distal], after = bent[tip] - bent[distal];
  EXPECT_NEAR(cv::norm(before), cv::norm(after), 1e-4);
  EXPECT_NEAR(before.dot(after), 0, 1e-3 * cv::norm(before) * cv::norm(before));  // 90 deg
  EXPECT_GT(after.z, 0.9 * cv::norm(after));  // it now points out of the palm
}

TEST_P(HandPose, SpreadTurnsTowardTheThumb) {
  HandShape shape = FindNamedPose("outstretched").shape;
  const cv::Point3d before = rig_->Fingertips(shape)[2];
  shape.fingers[2].spread_deg += 15;
  const cv::Point3d after = rig_->Fingertips(shape)[2];
  EXPECT_GT(ThumbSign() * (after.x - before.x), 15);
  EXPECT_NEAR(after.z, before.z, 5);  // in the palm's plane
}

TEST_P(HandPose, NamedPosesHoldOutTheirFingers) {
  const std::map<std::string, std::array<bool, 5>> expected = {
      {"outstretched", {true, true, true, true, true}},
      {"open_palm", {true, true, true, true, true}},
      {"fist", {false, false, false, false, false}},
      {"o_shape", {false, false, false, false, false}},
      {"one_finger", {false, true, false, false, false}},
      {"two_fingers", {false, true, true, false, false}},
      {"three_fingers", {false, true, true, true, false}},
      {"four_fingers", {false, true, true, true, true}},
      {"thumb_up", {true, false, false, false, false}},
      {"little_finger", {false, false, false, false, true}}};
  for (const auto& [name, fingers] : expected) {
    const HandShape& shape = FindNamedPose(name).shape;
    for (size_t f = 0; f < 5; ++f) EXPECT_EQ(IsExtended(shape.fingers[f]), fingers[f]) << name << f;
  }
  // Extended tips stand far from the palm centre, folded ones near it.
  const std::array<cv::Point3d, 5> fist = Tips("fist");
  for (const cv::Point3d& t : fist) EXPECT_LT(cv::norm(t), 75) << t;
}

TEST_P(HandPose, GesturesMapToShapes) {
  EXPECT_EQ(PoseForGesture("zoom_in").name, "open_palm");
  EXPECT_EQ(PoseForGesture("zoom_out").name, "o_shape");
  EXPECT_EQ(PoseForGesture("rotate_x").name, "one_finger");
  EXPECT_EQ(PoseForGesture("rotate_y").name, "two_fingers");
  EXPECT_EQ(PoseForGesture("rotate_z").name, "three_fingers");
  EXPECT_THROW(PoseForGesture("wave"), Error);
  EXPECT_THROW(FindNamedPose("jazz hands"), Error);
}

TEST_P(HandPose, InterpolationRunsBetweenPoses) {
  const HandShape& a = FindNamedPose("open_palm").shape;
  const HandShape& b = FindNamedPose("fist").shape;
  const auto tips = [&](double w) { return rig_->Fingertips(Interpolate(a, b, w)); };
  EXPECT_LT(cv::norm(tips(0)[1] - rig_->Fingertips(a)[1]), 1e-9);
  EXPECT_LT(cv::norm(tips(1)[1] - rig_->Fingertips(b)[1]), 1e-9);
  // Halfway, the index tip lies between the two ends' distances from the palm.
  const double mid = cv::norm(tips(0.5)[1]);
  EXPECT_LT(mid, cv::norm(tips(0)[1]));
  EXPECT_GT(mid, cv::norm(tips(1)[1]));
}

TEST_P(HandPose, KeypointsOfANamedPose) {
  const PoseKeypoints k = NamedPoseKeypoints("outstretched", GetParam());
  const std::array<cv::Point3d, 5> tips = Tips("outstretched");
  for (size_t f = 0; f < 5; ++f) EXPECT_LT(cv::norm(k.fingertips[f] - tips[f]), 1e-9);
  EXPECT_EQ(k.palm_center, cv::Point3d(0, 0, 0));
}

INSTANTIATE_TEST_SUITE_P(BothHands, HandPose, ::testing::Values(HandSide::kLeft, HandSide::kRight),
                         [](const auto& p) { return std::string(HandSideName(p.param)); });

TEST(HandPoseMirror, LeftAndRightAreMirrorImages) {
  const PoseKeypoints left = NamedPoseKeypoints("outstretched", HandSide::kLeft);
  const PoseKeypoints right = NamedPoseKeypoints("outstretched", HandSide::kRight);
  for (size_t f = 0; f < 5; ++f) {
    EXPECT_NEAR(left.fingertips[f].x, -right.fingertips[f].x, 4) << f;
    EXPECT_NEAR(left.fingertips[f].y, right.fingertips[f].y, 4) << f;
    EXPECT_NEAR(left.fingertips[f].z, right.fingertips[f].z, 4) << f;
  }
}

}  // namespace
}  // namespace handar
