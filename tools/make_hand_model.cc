// Writes the bundled hand model (assets/hand_model/default.json): the fingertips of the
// synthetic generator's outstretched left hand (synth/hand_pose.h, named pose
// "outstretched"), in the hand frame, with the palm centre at the origin.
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
    const auto tips = rig.Fingertips(FindNamedPose("outstretched").shape);
    HandModel model;
    for (int i = 0; i < 5; ++i) model.fingertips[i] = {tips[i].x, tips[i].y, tips[i].z};
    model.source =
        "synthetic generator: assets/models/generic-hand-left.glb in the named pose "
        "'outstretched' (build/tools/handar_make_hand_model)";
    WriteFileAtomically(out, HandModelToJson(model).dump(2) + "\n");
    std::cout << out << "\n";
  } catch (const Error& e) {
    std::cerr << "handar_make_hand_model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
