#include "render/model_pose.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "core/errors.h"

namespace handar {
namespace {

glm::mat4 Trs(const glm::vec3& t, const glm::quat& r, const glm::vec3& s) {
  return glm::translate(glm::mat4(1.0f), t) * glm::mat4_cast(r) * glm::scale(glm::mat4(1.0f), s);
}

glm::vec4 Hermite(const glm::vec4& p0, const glm::vec4& m0, const glm::vec4& p1,
                  const glm::vec4& m1, float t) {
  const float t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * p1 +
         (t3 - t2) * m1;
}

// Value of `channel` at time `t` (spec 3.11 and appendix C: interpolation).
glm::vec4 Sample(const GltfAnimationChannel& channel, float t) {
  const std::vector<float>& times = channel.times;
  const bool cubic = channel.interpolation == Interpolation::kCubicSpline;
  const auto value = [&](size_t k) { return channel.values[cubic ? 3 * k + 1 : k]; };
  if (t <= times.front()) return value(0);
  if (t >= times.back()) return value(times.size() - 1);
  const size_t k =
      static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const float dt = times[k + 1] - times[k];
  const float u = dt > 0 ? (t - times[k]) / dt : 0.0f;
  if (channel.interpolation == Interpolation::kStep) return value(k);
  if (cubic)
    return Hermite(value(k), dt * channel.values[3 * k + 2], value(k + 1),
                   dt * channel.values[3 * (k + 1)], u);
  if (channel.path != AnimationPath::kRotation) return glm::mix(value(k), value(k + 1), u);
  const glm::vec4 a = value(k), b = value(k + 1);
  const glm::quat q = glm::slerp(glm::quat(a.w, a.x, a.y, a.z), glm::quat(b.w, b.x, b.y, b.z), u);
  return {q.x, q.y, q.z, q.w};
}

}  // namespace

ModelPose::ModelPose(const GltfModel& model) : model_(model) { Reset(); }

void ModelPose::Reset() {
  const size_t n = model_.nodes.size();
  translation_.resize(n);
  rotation_.resize(n);
  scale_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    translation_[i] = model_.nodes[i].translation;
    rotation_[i] = model_.nodes[i].rotation;
    scale_[i] = model_.nodes[i].scale;
  }
  override_.assign(n, glm::mat4(1.0f));
  dirty_ = true;
}

void ModelPose::Animate(int index, double seconds) {
  if (index < 0 || index >= static_cast<int>(model_.animations.size()))
    throw InputError("render: model " + model_.path + " has no animation " + std::to_string(index));
  const GltfAnimation& animation = model_.animations[static_cast<size_t>(index)];
  const float t = animation.duration > 0
                      ? static_cast<float>(std::fmod(std::max(seconds, 0.0), animation.duration))
                      : 0.0f;
  for (const GltfAnimationChannel& channel : animation.channels) {
    const glm::vec4 v = Sample(channel, t);
    const size_t node = static_cast<size_t>(channel.node);
    if (channel.path == AnimationPath::kTranslation) translation_[node] = glm::vec3(v);
    if (channel.path == AnimationPath::kScale) scale_[node] = glm::vec3(v);
    if (channel.path == AnimationPath::kRotation)
      rotation_[node] = glm::normalize(glm::quat(v.w, v.x, v.y, v.z));
  }
  dirty_ = true;
}

void ModelPose::SetJointOverride(const std::string& joint, const glm::mat4& delta) {
  const int node = model_.FindNode(joint);
  if (node < 0) throw InputError("render: model " + model_.path + " has no joint '" + joint + "'");
  override_[static_cast<size_t>(node)] = delta;
  dirty_ = true;
}

void ModelPose::SetJointRotation(const std::string& joint, const glm::quat& rotation) {
  SetJointOverride(joint, glm::mat4_cast(rotation));
}

void ModelPose::Update() const {
  if (!dirty_) return;
  world_.assign(model_.nodes.size(), glm::mat4(1.0f));
  // Parents first: walk down from every root.
  std::vector<int> stack(model_.roots.rbegin(), model_.roots.rend());
  for (size_t i = 0; i < model_.nodes.size(); ++i)
    if (model_.nodes[i].parent < 0 && std::find(model_.roots.begin(), model_.roots.end(),
                                                static_cast<int>(i)) == model_.roots.end())
      stack.push_back(static_cast<int>(i));  // nodes outside the scene still get transforms
  while (!stack.empty()) {
    const size_t n = static_cast<size_t>(stack.back());
    stack.pop_back();
    const int parent = model_.nodes[n].parent;
    const glm::mat4 local = Trs(translation_[n], rotation_[n], scale_[n]) * override_[n];
    world_[n] = parent < 0 ? local : world_[static_cast<size_t>(parent)] * local;
    for (int child : model_.nodes[n].children) stack.push_back(child);
  }
  dirty_ = false;
}

const glm::mat4& ModelPose::NodeTransform(int node) const {
  Update();
  return world_.at(static_cast<size_t>(node));
}

std::vector<glm::mat4> ModelPose::JointMatrices(int skin, int node) const {
  Update();
  const GltfSkin& s = model_.skins.at(static_cast<size_t>(skin));
  const glm::mat4 inverse_mesh = glm::inverse(world_.at(static_cast<size_t>(node)));
  std::vector<glm::mat4> joints(s.joints.size());
  for (size_t j = 0; j < s.joints.size(); ++j)
    joints[j] = inverse_mesh * world_[static_cast<size_t>(s.joints[j])] * s.inverse_bind[j];
  return joints;
}

std::vector<glm::vec3> ModelPose::SkinnedPositions(int node, int primitive) const {
  const GltfNode& n = model_.nodes.at(static_cast<size_t>(node));
  const GltfPrimitive& p =
      model_.meshes.at(static_cast<size_t>(n.mesh)).primitives.at(static_cast<size_t>(primitive));
  const glm::mat4& mesh_to_model = NodeTransform(node);
  std::vector<glm::mat4> joints;
  if (n.skin >= 0 && !p.joints.empty()) joints = JointMatrices(n.skin, node);
  std::vector<glm::vec3> out(p.positions.size());
  for (size_t v = 0; v < p.positions.size(); ++v) {
    glm::mat4 skin(1.0f);
    if (!joints.empty()) {
      skin = glm::mat4(0.0f);
      for (int k = 0; k < 4; ++k)
        if (p.weights[v][k] != 0) skin += p.weights[v][k] * joints.at(p.joints[v][k]);
    }
    out[v] = glm::vec3(mesh_to_model * skin * glm::vec4(p.positions[v], 1.0f));
  }
  return out;
}

void BendChain(const std::vector<std::string>& joints, const std::vector<float>& angles_rad,
               const glm::vec3& axis, ModelPose* pose) {
  const GltfModel& model = pose->model();
  std::vector<int> nodes;
  for (const std::string& name : joints) {
    nodes.push_back(model.FindNode(name));
    if (nodes.back() < 0)
      throw InputError("render: model " + model.path + " has no joint '" + name + "'");
    pose->SetJointOverride(name, glm::mat4(1.0f));
  }
  // Model-space rest transforms, then the accumulated bend W_k applied to joints k...
  std::vector<glm::mat4> rest, bent;
  for (int node : nodes) rest.push_back(pose->NodeTransform(node));
  bent = rest;
  for (size_t k = 0; k < nodes.size() && k < angles_rad.size(); ++k) {
    // Rotation about joint k's current origin, around its own axis.
    const glm::mat4 turn =
        bent[k] * glm::rotate(glm::mat4(1.0f), angles_rad[k], axis) * glm::inverse(bent[k]);
    for (size_t i = k; i < nodes.size(); ++i) bent[i] = turn * bent[i];
  }
  // world_i = parent_i * trs_i * delta_i must become bent_i, where the parent moved too
  // when it is in the chain (nested rigs) and stayed put otherwise (flat rigs).
  for (size_t i = 0; i < nodes.size(); ++i) {
    const int parent = model.nodes[static_cast<size_t>(nodes[i])].parent;
    glm::mat4 parent_rest(1.0f), parent_bent(1.0f);
    if (parent >= 0) parent_rest = parent_bent = pose->NodeTransform(parent);
    for (size_t j = 0; j < i; ++j)
      if (nodes[j] == parent) parent_rest = rest[j], parent_bent = bent[j];
    pose->SetJointOverride(
        joints[i], glm::inverse(rest[i]) * parent_rest * glm::inverse(parent_bent) * bent[i]);
  }
}

}  // namespace handar
