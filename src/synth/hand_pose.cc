#include "synth/hand_pose.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "core/errors.h"
#include "core/paths.h"

namespace handar {
namespace {

constexpr std::array<const char*, 5> kChainPrefix = {"thumb-", "index-finger-", "middle-finger-",
                                                     "ring-finger-", "pinky-finger-"};

double Radians(double deg) { return deg * M_PI / 180.0; }

glm::vec3 Position(const glm::mat4& m) { return glm::vec3(m[3]); }

// `v` without its component along unit `axis`, normalised.
glm::vec3 Orthogonal(const glm::vec3& v, const glm::vec3& axis) {
  return glm::normalize(v - glm::dot(v, axis) * axis);
}

FingerAngles Finger(double f0, double f1, double f2, double spread = 0) {
  return FingerAngles{{f0, f1, f2}, spread};
}

// Shapes by eye on renders of the bundled hands (tests/synth checks which fingers each
// leaves extended). Fingers held out are spread so their silhouettes stay apart.
std::vector<NamedPose> MakeNamedPoses() {
  const FingerAngles straight_thumb = Finger(0, 0, 0, 8);
  const FingerAngles folded_thumb = Finger(20, 30, 40, -15);
  const FingerAngles curled = Finger(85, 100, 65);
  std::vector<NamedPose> poses;
  poses.push_back({"outstretched",
                   "",
                   {{straight_thumb, Finger(0, 0, 0, 10), Finger(0, 0, 0, 1), Finger(0, 0, 0, -9),
                     Finger(0, 0, 0, -20)}}});
  poses.push_back({"relaxed",
                   "",
                   {{Finger(10, 15, 15), Finger(20, 30, 20, 4), Finger(25, 35, 20),
                     Finger(30, 40, 20, -4), Finger(35, 45, 25, -8)}}});
  poses.push_back({"fist", "", {{folded_thumb, curled, curled, curled, curled}}});
  poses.push_back({"open_palm",
                   "zoom_in",
                   {{Finger(0, 0, 0, 12), Finger(0, 0, 0, 9), Finger(0, 0, 0, 0),
                     Finger(0, 0, 0, -9), Finger(0, 0, 0, -18)}}});
  poses.push_back({"o_shape",
                   "zoom_out",
                   {{Finger(30, 30, 25, -10), Finger(40, 65, 45), Finger(45, 65, 45),
                     Finger(50, 65, 45), Finger(55, 65, 45)}}});
  poses.push_back(
      {"one_finger", "rotate_x", {{folded_thumb, Finger(0, 0, 0, 0), curled, curled, curled}}});
  poses.push_back({"two_fingers",
                   "rotate_y",
                   {{folded_thumb, Finger(0, 0, 0, 8), Finger(0, 0, 0, -6), curled, curled}}});
  poses.push_back(
      {"three_fingers",
       "rotate_z",
       {{folded_thumb, Finger(0, 0, 0, 9), Finger(0, 0, 0, 0), Finger(0, 0, 0, -9), curled}}});
  poses.push_back({"four_fingers",
                   "",
                   {{folded_thumb, Finger(0, 0, 0, 10), Finger(0, 0, 0, 1), Finger(0, 0, 0, -9),
                     Finger(0, 0, 0, -20)}}});
  poses.push_back(
      {"thumb_up", "", {{Finger(0, 0, 0, 25), curled, curled, curled, curled}}});
  poses.push_back(
      {"little_finger", "", {{folded_thumb, curled, curled, curled, Finger(0, 0, 0, -12)}}});
  return poses;
}

}  // namespace

HandShape Interpolate(const HandShape& a, const HandShape& b, double w) {
  HandShape out;
  for (size_t f = 0; f < 5; ++f) {
    for (size_t j = 0; j < 3; ++j)
      out.fingers[f].flexion_deg[j] =
          (1 - w) * a.fingers[f].flexion_deg[j] + w * b.fingers[f].flexion_deg[j];
    out.fingers[f].spread_deg = (1 - w) * a.fingers[f].spread_deg + w * b.fingers[f].spread_deg;
  }
  return out;
}

bool IsExtended(const FingerAngles& finger) {
  return finger.flexion_deg[0] + finger.flexion_deg[1] + finger.flexion_deg[2] <
         kExtendedMaxFlexionDeg;
}

const std::vector<NamedPose>& NamedPoses() {
  static const std::vector<NamedPose> poses = MakeNamedPoses();
  return poses;
}

const NamedPose& FindNamedPose(const std::string& name) {
  std::string names;
  for (const NamedPose& p : NamedPoses()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw InputError("synth: unknown pose '" + name + "' (known: " + names + ")");
}

const NamedPose& PoseForGesture(const std::string& gesture) {
  for (const NamedPose& p : NamedPoses())
    if (!p.gesture.empty() && p.gesture == gesture) return p;
  std::string names;
  for (const std::string& g : GestureNames()) names += (names.empty() ? "" : ", ") + g;
  throw InputError("synth: unknown gesture '" + gesture + "' (known: " + names + ", none)");
}

std::vector<std::string> GestureNames() {
  std::vector<std::string> names;
  for (const NamedPose& p : NamedPoses())
    if (!p.gesture.empty()) names.push_back(p.gesture);
  return names;
}

HandRig::HandRig(const GltfModel& model, HandSide side) : side_(side) {
  ModelPose rest_pose(model);
  int parent = -2;
  const auto add = [&](const std::string& name) {
    const int node = model.FindNode(name);
    if (node < 0) throw InputError("synth: " + model.path + " has no joint '" + name + "'");
    const int p = model.nodes[static_cast<size_t>(node)].parent;
    if (parent != -2 && p != parent)
      throw InputError("synth: " + model.path + " is not a flat rig (joint '" + name + "')");
    parent = p;
    joint_names_.push_back(name);
    rest_.push_back(rest_pose.NodeTransform(node));
    return static_cast<int>(joint_names_.size()) - 1;
  };
  const int wrist = add("wrist");
  for (size_t f = 0; f < 5; ++f) {
    const std::string p = kChainPrefix[f];
    const std::array<std::string, 4> names =
        f == 0 ? std::array<std::string, 4>{p + "metacarpal", p + "phalanx-proximal",
                                            p + "phalanx-distal", p + "tip"}
               : std::array<std::string, 4>{p + "phalanx-proximal", p + "phalanx-intermediate",
                                            p + "phalanx-distal", p + "tip"};
    if (f > 0) add(p + "metacarpal");
    for (size_t j = 0; j < 4; ++j) chains_[f].joints[j] = add(names[j]);
  }
  const auto at = [&](int joint) { return Position(rest_[static_cast<size_t>(joint)]); };
  const auto base = [&](size_t f) { return at(chains_[f].joints[0]); };
  const auto tip = [&](size_t f) { return at(chains_[f].joints[3]); };

  // Palm plane through the wrist and the index and little knuckles; its normal points to
  // the palm side, where the resting thumb lies.
  const glm::vec3 w = at(wrist);
  glm::vec3 n = glm::normalize(glm::cross(base(1) - w, base(4) - w));
  if (glm::dot(n, tip(0) - w) < 0) n = -n;
  const glm::vec3 knuckles = (base(1) + base(2) + base(3) + base(4)) / 4.0f;
  const glm::vec3 ulnar = Orthogonal(base(4) - base(1), n);
  const glm::vec3 c = w + static_cast<float>(kPalmCentreAlong) * (knuckles - w) +
                      static_cast<float>(kPalmCentreAcrossMm / 1000.0) * ulnar;
  const glm::vec3 y = Orthogonal(base(2) - c, n);
  const glm::vec3 x = glm::cross(y, n);
  cv::Matx44d m = cv::Matx44d::eye();
  const glm::vec3 axes[3] = {x, y, n};
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) m(r, k) = 1000.0 * axes[r][k];
    m(r, 3) = -1000.0 * glm::dot(axes[r], c);
  }
  model_to_hand_ = m;

  MeasureFingertips(model, rest_pose);
  for (size_t f = 0; f < 5; ++f) {
    const glm::vec3 d = glm::normalize(tip(f) - base(f));
    // Toward the thumb: the side of the middle finger the thumb's base is on.
    const float thumb_side = glm::dot(glm::cross(n, d), base(0) - base(2)) > 0 ? 1.0f : -1.0f;
    if (f == 0) {
      // The thumb curls toward the palm centre and a little out of the palm.
      chains_[f].flex_axis = glm::cross(d, Orthogonal(glm::normalize(c - base(0)) + 0.5f * n, d));
      // Away from the fingers: the index knuckle's side, reversed.
      const float index_side = glm::dot(glm::cross(n, d), base(1) - base(0)) > 0 ? 1.0f : -1.0f;
      chains_[f].spread_axis = -index_side * n;
    } else {
      chains_[f].flex_axis = glm::cross(d, Orthogonal(n, d));
      chains_[f].spread_axis = thumb_side * n;
    }
  }
}

void HandRig::MeasureFingertips(const GltfModel& model, const ModelPose& rest_pose) {
  std::vector<glm::vec3> vertices;
  for (size_t n = 0; n < model.nodes.size(); ++n)
    if (model.nodes[n].mesh >= 0 && model.nodes[n].skin >= 0) {
      const GltfMesh& mesh = model.meshes[static_cast<size_t>(model.nodes[n].mesh)];
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const std::vector<glm::vec3> v =
            rest_pose.SkinnedPositions(static_cast<int>(n), static_cast<int>(p));
        vertices.insert(vertices.end(), v.begin(), v.end());
      }
    }
  if (vertices.empty()) throw InputError("synth: " + model.path + " has no skinned mesh");
  constexpr float kFingerRadiusM = 0.012f;  // vertices this near the axis belong to the finger
  for (size_t f = 0; f < 5; ++f) {
    const glm::vec3 distal = Position(rest_[static_cast<size_t>(chains_[f].joints[2])]);
    const glm::vec3 tip = Position(rest_[static_cast<size_t>(chains_[f].joints[3])]);
    const float bone = glm::length(tip - distal);
    const glm::vec3 axis = (tip - distal) / bone;
    float end = bone;
    for (const glm::vec3& v : vertices) {
      const float along = glm::dot(v - distal, axis);
      if (along > 0 && glm::length(v - distal - along * axis) < kFingerRadiusM)
        end = std::max(end, along);
    }
    tip_extension_m_[f] = end - bone - kFingertipInsetMm / 1000.0;
  }
}

std::vector<glm::mat4> HandRig::Posed(const HandShape& shape) const {
  std::vector<glm::mat4> posed = rest_;
  for (size_t f = 0; f < 5; ++f) {
    const Chain& chain = chains_[f];
    const FingerAngles& a = shape.fingers[f];
    glm::mat4 carried(1.0f);  // rotation accumulated by the joints above
    for (size_t k = 0; k < 3; ++k) {
      const glm::vec3 p = Position(posed[static_cast<size_t>(chain.joints[k])]);
      const glm::vec3 flex = glm::vec3(carried * glm::vec4(chain.flex_axis, 0));
      glm::mat4 turn = glm::rotate(glm::mat4(1.0f), static_cast<float>(Radians(a.flexion_deg[k])),
                                   glm::normalize(flex));
      if (k == 0)
        turn = glm::rotate(glm::mat4(1.0f), static_cast<float>(Radians(a.spread_deg)),
                           glm::normalize(chain.spread_axis)) *
               turn;
      const glm::mat4 about_joint =
          glm::translate(glm::mat4(1.0f), p) * turn * glm::translate(glm::mat4(1.0f), -p);
      for (size_t i = k; i < 4; ++i) {
        glm::mat4& j = posed[static_cast<size_t>(chain.joints[i])];
        j = about_joint * j;
      }
      carried = turn * carried;
    }
  }
  return posed;
}

void HandRig::Apply(const HandShape& shape, ModelPose* pose) const {
  const std::vector<glm::mat4> posed = Posed(shape);
  // Flat rig: world = parent · rest-local · override with the parent unmoved, so the
  // override that yields `posed` is rest⁻¹ · posed.
  for (size_t j = 0; j < joint_names_.size(); ++j)
    pose->SetJointOverride(joint_names_[j], glm::inverse(rest_[j]) * posed[j]);
}

std::vector<cv::Point3d> HandRig::Joints(const HandShape& shape) const {
  const std::vector<glm::mat4> posed = Posed(shape);
  std::vector<cv::Point3d> out;
  out.reserve(posed.size());
  for (const glm::mat4& m : posed) {
    const cv::Vec4d p = model_to_hand_ * cv::Vec4d(m[3][0], m[3][1], m[3][2], 1.0);
    out.emplace_back(p[0], p[1], p[2]);
  }
  return out;
}

std::array<cv::Point3d, 5> HandRig::Fingertips(const HandShape& shape) const {
  const std::vector<cv::Point3d> joints = Joints(shape);
  std::array<cv::Point3d, 5> tips;
  for (size_t f = 0; f < 5; ++f) {
    const cv::Point3d& distal = joints[static_cast<size_t>(chains_[f].joints[2])];
    const cv::Point3d& tip = joints[static_cast<size_t>(chains_[f].joints[3])];
    const cv::Point3d bone = tip - distal;
    tips[f] = tip + bone * (1000.0 * tip_extension_m_[f] / cv::norm(bone));
  }
  return tips;
}

cv::Point3d HandRig::wrist() const {
  const glm::vec3 w = Position(rest_[0]);
  const cv::Vec4d p = model_to_hand_ * cv::Vec4d(w.x, w.y, w.z, 1.0);
  return {p[0], p[1], p[2]};
}

std::string HandModelPath(HandSide side) {
  return DataPath(std::string("assets/models/generic-hand-") +
                  (side == HandSide::kRight ? "right" : "left") + ".glb");
}

PoseKeypoints NamedPoseKeypoints(const std::string& pose, HandSide side) {
  const GltfModel model = LoadGltf(HandModelPath(side));
  const HandRig rig(model, side);
  return {rig.Fingertips(FindNamedPose(pose).shape), cv::Point3d(0, 0, 0)};
}

}  // namespace handar
