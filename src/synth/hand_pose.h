// Posing the bundled rigged hands (assets/models/generic-hand-{left,right}.glb, a flat
// WebXR-style rig: every joint a child of the armature) from joint angles, and the hand
// frame every stage of handar measures poses in.
//
// Hand frame (fixed contract, docs/architecture.md, "JSON lines"): millimetres; origin at the
// palm centre; z the palm normal pointing out of the palm (palm side); y from the palm
// centre toward the middle finger (palm centre → middle-finger knuckle, the
// `middle-finger-phalanx-proximal` joint, made orthogonal to z); x = y × z.
//
// Palm centre: the point of the palm's mid-plane (the plane of the wrist and the
// knuckle joints, which lie inside the palm at about half its thickness) at
//   c = wrist + kPalmCentreAlong · (mean knuckle − wrist) + kPalmCentreAcrossMm · ulnar,
// with ulnar the in-plane unit vector from the index toward the little-finger knuckle
// (knuckle: the `*-phalanx-proximal` joint). The two constants were measured so that c
// projects onto the centre of the largest inscribed circle of the rendered outstretched
// hand's silhouette with its forearm (what HandExtractor reports as the palm centre),
// seen frontally at 40-50 cm: over 12 such renders (seeds 1-12, skin type 3) the detected
// centre lies on average 0.5 mm across and 0.4 mm along the hand from c.
// tests/synth/foundation_on_synth_test.cc checks the agreement on moving hands.
//
// Fingertips: the rig's `*-tip` joints lie about 9 mm inside the end of the finger's
// mesh, short of where a silhouette's tip (and so the detector's) is. A fingertip here is
// the point on the distal bone's axis (distal joint → tip joint) kFingertipInsetMm short
// of the mesh's end along that axis (measured once on the rest mesh), so it projects
// onto the finger's silhouette near its extreme and still inside it.
//
// Flexion is about each finger's own joint axis: at rest, a finger's flexion axis is
// d × n (d: knuckle → tip, n: palm normal made orthogonal to d), so positive flexion
// curls the finger toward the palm; spread (abduction) turns the finger about the palm
// normal at its knuckle, positive toward the thumb. The axes are carried down the
// chain, so every joint bends about its own (already moved) axis. The thumb bends at
// its carpometacarpal, metacarpophalangeal and interphalangeal joints toward the palm
// centre; its spread turns it about the palm normal, positive away from the fingers.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/types.h"
#include "render/gltf_model.h"
#include "render/model_pose.h"

namespace handar {

// Angles of one finger in degrees: flexion at its three joints, proximal first
// (thumb: CMC, MCP, IP; fingers: MCP, PIP, DIP), and spread at the first joint.
struct FingerAngles {
  std::array<double, 3> flexion_deg{0, 0, 0};
  double spread_deg = 0;
};

// A hand shape: five fingers, thumb→little.
struct HandShape {
  std::array<FingerAngles, 5> fingers;
};

// (1 − w)·a + w·b, angle by angle.
HandShape Interpolate(const HandShape& a, const HandShape& b, double w);

// A finger counts as extended when its summed flexion is below this (degrees).
inline constexpr double kExtendedMaxFlexionDeg = 45.0;
bool IsExtended(const FingerAngles& finger);

// The named-pose library. Gesture shapes carry the hand-mouse command they show.
struct NamedPose {
  std::string name;
  std::string gesture;  // command name, empty for none
  HandShape shape;
};
// "outstretched" (the marker: fingers straight and spread), "relaxed", "fist",
// "open_palm" (zoom_in), "o_shape" (zoom_out), "one_finger" (rotate_x, index),
// "two_fingers" (rotate_y, index + middle), "three_fingers" (rotate_z, index + middle +
// ring), "four_fingers" (no command: thumb folded), "thumb_up" and "little_finger" (no
// command: the one finger held out is the thumb or the little finger).
const std::vector<NamedPose>& NamedPoses();
// InputError listing the names for an unknown one.
const NamedPose& FindNamedPose(const std::string& name);
// The named pose that shows hand-mouse command `gesture`; InputError when none does.
const NamedPose& PoseForGesture(const std::string& gesture);
// The gesture command names, in NamedPoses() order.
std::vector<std::string> GestureNames();

// The rig of one bundled hand model, read once: rest joint positions, the hand frame,
// the joint axes. Applies a HandShape to a ModelPose of the same model and gives the
// posed joints in the hand frame.
class HandRig {
 public:
  // `model` must be one of the bundled hands (the 25 joints by their WebXR names, flat
  // rig); InputError otherwise. `side` says which hand it is.
  HandRig(const GltfModel& model, HandSide side);

  // Sets the joint overrides of `pose` for `shape`.
  void Apply(const HandShape& shape, ModelPose* pose) const;
  // The five fingertips of `shape` (see the file comment) in the hand frame (mm),
  // thumb→little.
  std::array<cv::Point3d, 5> Fingertips(const HandShape& shape) const;
  // Every joint of `shape` (rig order, names by JointNames()) in the hand frame (mm).
  std::vector<cv::Point3d> Joints(const HandShape& shape) const;
  const std::vector<std::string>& JointNames() const { return joint_names_; }

  // Model (metres, glTF model space) to hand frame (mm), and back.
  const cv::Matx44d& model_to_hand() const { return model_to_hand_; }
  cv::Matx44d hand_to_model() const { return model_to_hand_.inv(); }
  // The wrist joint in the hand frame (mm): where a forearm attaches.
  cv::Point3d wrist() const;
  HandSide side() const { return side_; }

  // Measured palm-centre constants (see the file comment).
  static constexpr double kPalmCentreAlong = 0.65;
  static constexpr double kPalmCentreAcrossMm = -3.7;  // negative: toward the thumb
  static constexpr double kFingertipInsetMm = 1.5;

 private:
  struct Chain {
    std::array<int, 4> joints;         // indices into joint_names_: base → tip
    glm::vec3 flex_axis, spread_axis;  // model space, at rest
  };
  // tip_extension_m_ from the rest mesh: how far each finger reaches past its tip joint.
  void MeasureFingertips(const GltfModel& model, const ModelPose& rest_pose);
  // Model-space transforms of every rig joint for `shape`.
  std::vector<glm::mat4> Posed(const HandShape& shape) const;

  HandSide side_;
  std::vector<std::string> joint_names_;
  std::vector<glm::mat4> rest_;  // model space
  std::array<Chain, 5> chains_;
  std::array<double, 5> tip_extension_m_{};  // tip joint → fingertip along the distal bone
  cv::Matx44d model_to_hand_;
};

// The named pose's fingertips and palm centre in the hand frame (mm) of the bundled
// `side` hand, loaded from assets/models (for the default hand model file).
struct PoseKeypoints {
  std::array<cv::Point3d, 5> fingertips;  // thumb→little
  cv::Point3d palm_center;                // (0, 0, 0) by definition of the frame
};
PoseKeypoints NamedPoseKeypoints(const std::string& pose, HandSide side);

// assets/models/generic-hand-<side>.glb under the data root.
std::string HandModelPath(HandSide side);

}  // namespace handar
