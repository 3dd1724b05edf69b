// The bundled hand model against the synthetic generator it was made from: its tips are
// the outstretched left hand's fingertips as the detector finds them, triangulated over
// rendered views (synth/hand_model_fit.h), so a change to the rig or to the detector that
// is not followed by build/tools/handar_make_hand_model fails here instead of silently
// tilting every pose measured on synthetic scenes.
#include <gtest/gtest.h>

#include "core/paths.h"
#include "render/gltf_model.h"
#include "synth/hand_model_fit.h"
#include "synth/hand_pose.h"
#include "vision/hand_model.h"

namespace handar {
namespace {

TEST(BundledHandModel, HoldsTheDetectedTipsOfTheSyntheticHand) {
  const HandModel model = LoadHandModel(DataPath(kDefaultHandModel));
  const HandModelFit fit =
      FitHandModelToDetector(SynthParams{}, HandFeatureParams{}, HandModelFitSpec{});
  EXPECT_LT(model.palm_center.norm(), 1e-9);
  for (int f = 0; f < 5; ++f) {
    // The file keeps 1e-3 mm; rendering and detection are deterministic.
    EXPECT_LT((model.fingertips[f] - fit.model.fingertips[f]).norm(), 0.01) << "finger " << f;
    // Measured: 41-48 views per finger, RMS 0.9-3.9 px (docs/pose.md, "Hand model").
    EXPECT_GE(fit.rays[f], 10) << "finger " << f;
    EXPECT_LT(fit.rms_px[f], 6.0) << "finger " << f;
  }
}

// The detected tips lie at the ends of the fingers' silhouettes: within a few millimetres
// of the generator's fingertips, never at another finger.
TEST(BundledHandModel, TipsLieAtTheGeneratorsFingertips) {
  const HandModel model = LoadHandModel(DataPath(kDefaultHandModel));
  const GltfModel hand = LoadGltf(HandModelPath(HandSide::kLeft));
  const HandRig rig(hand, HandSide::kLeft);
  const std::array<cv::Point3d, 5> tips = rig.Fingertips(FindNamedPose("outstretched").shape);
  for (int f = 0; f < 5; ++f) {
    const Eigen::Vector3d tip(tips[f].x, tips[f].y, tips[f].z);
    EXPECT_LT((model.fingertips[f] - tip).norm(), 4.0) << "finger " << f;
  }
}

}  // namespace
}  // namespace handar
