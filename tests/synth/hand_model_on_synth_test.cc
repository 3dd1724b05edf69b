// The bundled hand model against the synthetic generator it was made from: its tips are
// the outstretched left hand's finger ends (the generator's fingertips carried
// kFingertipInsetMm further along the distal bone), so a change to the rig that is not
// followed by build/tools/handar_make_hand_model fails here instead of silently tilting
// every pose measured on synthetic scenes.
#include <gtest/gtest.h>

#include "core/paths.h"
#include "render/gltf_model.h"
#include "synth/hand_pose.h"
#include "vision/hand_model.h"

namespace handar {
namespace {

TEST(BundledHandModel, HoldsTheSyntheticHandsFingerEnds) {
  const HandModel model = LoadHandModel(DataPath(kDefaultHandModel));
  const GltfModel hand = LoadGltf(HandModelPath(HandSide::kLeft));
  const HandRig rig(hand, HandSide::kLeft);
  const HandShape& shape = FindNamedPose("outstretched").shape;
  const std::array<cv::Point3d, 5> tips = rig.Fingertips(shape);
  const std::vector<cv::Point3d> joints = rig.Joints(shape);
  std::vector<cv::Point3d> distal;
  for (size_t j = 0; j < joints.size(); ++j)
    if (rig.JointNames()[j].ends_with("phalanx-distal")) distal.push_back(joints[j]);
  ASSERT_EQ(distal.size(), 5u);
  EXPECT_LT(model.palm_center.norm(), 1e-9);
  for (size_t f = 0; f < 5; ++f) {
    const cv::Point3d end(model.fingertips[f].x(), model.fingertips[f].y(),
                          model.fingertips[f].z());
    const cv::Point3d beyond = end - tips[f], bone = tips[f] - distal[f];
    // 1.5 mm past the generator's fingertip, along the distal bone (JSON keeps 1e-3 mm).
    EXPECT_NEAR(cv::norm(beyond), HandRig::kFingertipInsetMm, 0.01) << "finger " << f;
    EXPECT_GT(beyond.dot(bone) / (cv::norm(beyond) * cv::norm(bone)), 0.9999) << "finger " << f;
  }
}

}  // namespace
}  // namespace handar
