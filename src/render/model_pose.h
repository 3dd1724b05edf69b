// The pose of one glTF model instance: each node's local transform (rest TRS from the
// file, animated by a sampled glTF animation, then multiplied by a per-joint override
// set from code), the resulting model-space node transforms, and the joint matrices
// of linear-blend skinning, jointMatrix_j = inverse(meshNode) * joint_j * inverseBind_j
// (glTF 2.0 spec 3.7.3). A rigged hand is posed by joint name through the overrides.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

#include "render/gltf_model.h"

namespace handar {

class ModelPose {
 public:
  explicit ModelPose(const GltfModel& model);

  // Back to the file's rest pose: no animation, no overrides.
  void Reset();
  // Samples animation `index` at `seconds` (wrapped into its duration) into the local
  // transforms of the nodes it drives; InputError for a missing animation.
  void Animate(int index, double seconds);
  // Post-multiplies `joint`'s local transform by `delta` (applied in the joint's own
  // frame, before its rest transform): children of the joint follow. Replaces an
  // earlier override of the same joint. InputError naming an unknown joint.
  void SetJointOverride(const std::string& joint, const glm::mat4& delta);
  // Same with a rotation about the joint's origin.
  void SetJointRotation(const std::string& joint, const glm::quat& rotation);

  // Node transforms in model space (recomputed lazily after a change).
  const glm::mat4& NodeTransform(int node) const;
  // Joint matrices of skin `skin` as seen from mesh node `node`.
  std::vector<glm::mat4> JointMatrices(int skin, int node) const;
  // Positions of primitive `primitive` of node `node`'s mesh in model space, skinned on
  // the CPU with the same matrices the vertex shader uses.
  std::vector<glm::vec3> SkinnedPositions(int node, int primitive) const;

  const GltfModel& model() const { return model_; }

 private:
  void Update() const;

  const GltfModel& model_;
  std::vector<glm::vec3> translation_, scale_;
  std::vector<glm::quat> rotation_;
  std::vector<glm::mat4> override_;
  mutable std::vector<glm::mat4> world_;
  mutable bool dirty_ = true;
};

// Rotations that bend a chain of joints (e.g. one finger, proximal to tip) as one
// kinematic chain even when the rig is flat (every joint a child of the same node, as
// in the WebXR hand models): joint k turns by angles[k] about `axis` (in joint k's
// frame) at its origin, carrying the joints after it. Sets the overrides on `pose`.
void BendChain(const std::vector<std::string>& joints, const std::vector<float>& angles_rad,
               const glm::vec3& axis, ModelPose* pose);

}  // namespace handar
