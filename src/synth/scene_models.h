// The generated parts of a synthetic scene, as in-memory glTF models in hand-frame
// millimetres (synth/hand_pose.h), so they are drawn with the hand's own pose:
//  - a forearm: a tapered elliptic cylinder from inside the wrist toward the elbow,
//    rigid in the hand frame, closed at the far end;
//  - a printed ArUco marker (DICT_4X4_50) on a white card, rigidly fixed beside the hand
//    like the calibration grid under the hand in 004, facing the palm's way.
#pragma once

#include <opencv2/core.hpp>

#include "render/gltf_model.h"

namespace handar {

// A forearm leaving the wrist (hand frame, mm) along −y; material 0 is its skin.
GltfModel MakeForearmModel(const cv::Point3d& wrist_mm);

// Where the marker sits in the hand frame: its centre, and its axes equal to the hand
// frame's (x right, y up on the printed marker, z out of the card toward the palm side).
cv::Point3d MarkerCentreInHand(double size_mm);

// The marker card: black-bordered ArUco code `id` of side `size_mm` with a white margin
// of a quarter side, centred on MarkerCentreInHand.
GltfModel MakeMarkerModel(int id, double size_mm);

}  // namespace handar
