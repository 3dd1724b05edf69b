// Writes the bundled hand model (assets/hand_model/default.json): the finger ends of the
// synthetic generator's outstretched left hand (synth/hand_pose.h, named pose
// "outstretched"), in the hand frame, with the palm centre at the origin. A finger's end
// is where the silhouette's tip and so the detector's fingertip lies: the generator's
// fingertip carried kFingertipInsetMm further along the distal bone (a model measured
// with `handar calibrate-hand` also holds the detected tips).
//   build/tools/handar_make_hand_model [OUT.json]
#include <iostream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/paths.h"
#include "render/gltf_model.h"
#include "synth/hand_pose.h"
#include "vision/hand_model.h"

int main(int argc, char** argv) {
  using namespace handar;
  const std::string out = argc > 1 ? argv[1] : DataPath(kDefaultHandModel);
  try {
    const GltfModel hand = LoadGltf(DataPath("assets/models/generic-hand-left.glb"));
    const HandRig rig(hand, HandSide::kLeft);
    const HandShape& shape = FindNamedPose("outstretched").shape;
    const auto tips = rig.Fingertips(shape);
    const std::vector<cv::Point3d> joints = rig.Joints(shape);
    std::vector<cv::Point3d> distal;  // thumb→little, in rig order
    for (size_t j = 0; j < joints.size(); ++j)
      if (rig.JointNames()[j].ends_with("phalanx-distal")) distal.push_back(joints[j]);
    if (distal.size() != 5) throw InputError("hand rig: expected five distal phalanges");
    HandModel model;
    for (size_t i = 0; i < 5; ++i) {
      const cv::Point3d axis = (tips[i] - distal[i]) * (1.0 / cv::norm(tips[i] - distal[i]));
      const cv::Point3d end = tips[i] + axis * HandRig::kFingertipInsetMm;
      model.fingertips[i] = {end.x, end.y, end.z};
    }
    model.source =
        "synthetic generator: assets/models/generic-hand-left.glb in the named pose "
        "'outstretched', finger ends (build/tools/handar_make_hand_model)";
    WriteFileAtomically(out, HandModelToJson(model).dump(2) + "\n");
    std::cout << out << "\n";
  } catch (const Error& e) {
    std::cerr << "handar_make_hand_model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
