// Poses: skinning (a posed joint moves the vertices bound to it, and no others, on the
// CPU and in the rendered frame), kinematic chains on the flat hand rig, node
// hierarchies and animation sampling (linear, step, cubic spline, wrap-around).
#include "render/model_pose.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/paths.h"
#include "test_scenes.h"

namespace handar {
namespace {

const std::vector<std::string> kIndexChain = {"index-finger-phalanx-proximal",
                                              "index-finger-phalanx-intermediate",
                                              "index-finger-phalanx-distal", "index-finger-tip"};

const GltfModel& LeftHand() {
  static const GltfModel hand = LoadGltf(DataPath("assets/models/generic-hand-left.glb"));
  return hand;
}

// Skin weight of vertex `v` on the joints (skin indices) in `joints`.
float WeightOn(const GltfPrimitive& p, size_t v, const std::vector<int>& joints) {
  float w = 0;
  for (int k = 0; k < 4; ++k)
    if (std::find(joints.begin(), joints.end(), p.joints[v][k]) != joints.end())
      w += p.weights[v][k];
  return w;
}

std::vector<int> SkinIndices(const GltfModel& model, const std::vector<std::string>& names) {
  std::vector<int> out;
  const std::vector<int>& joints = model.skins[0].joints;
  for (const std::string& name : names)
    out.push_back(static_cast<int>(std::find(joints.begin(), joints.end(), model.FindNode(name)) -
                                   joints.begin()));
  return out;
}

int MeshNode(const GltfModel& model) {
  for (size_t i = 0; i < model.nodes.size(); ++i)
    if (model.nodes[i].mesh >= 0) return static_cast<int>(i);
  return -1;
}

TEST(ModelPose, RestPoseSkinsToTheBindPose) {
  const GltfModel& hand = LeftHand();
  const int node = MeshNode(hand);
  const std::vector<glm::vec3> skinned = ModelPose(hand).SkinnedPositions(node, 0);
  const std::vector<glm::vec3>& bind = hand.meshes[0].primitives[0].positions;
  double worst = 0;
  for (size_t v = 0; v < bind.size(); ++v)
    worst = std::max(worst, double(glm::length(skinned[v] - bind[v])));
  EXPECT_LT(worst, 1e-4);  // metres
}

TEST(ModelPose, BendingAFingerMovesItsVerticesAndNoOthers) {
  const GltfModel& hand = LeftHand();
  const int node = MeshNode(hand);
  const GltfPrimitive& p = hand.meshes[0].primitives[0];
  ModelPose pose(hand);
  const std::vector<glm::vec3> rest = pose.SkinnedPositions(node, 0);
  BendChain(kIndexChain, {0.9f, 1.0f, 0.7f, 0.0f}, glm::vec3(0, 1, 0), &pose);
  const std::vector<glm::vec3> bent = pose.SkinnedPositions(node, 0);
  const std::vector<int> index = SkinIndices(hand, kIndexChain);
  int moved = 0, still = 0;
  for (size_t v = 0; v < p.positions.size(); ++v) {
    const float w = WeightOn(p, v, index);
    const float distance = glm::length(bent[v] - rest[v]);
    if (w == 0) {
      EXPECT_LT(distance, 1e-6) << "vertex " << v << " has no weight on the index finger";
      ++still;
    } else if (w > 0.99f) {
      EXPECT_GT(distance, 0.003) << "vertex " << v << " is bound to the index finger only";
      ++moved;
    }
  }
  EXPECT_GT(moved, 50);
  EXPECT_GT(still, 500);
  // The tip joint travels toward the palm: its distance to the wrist shrinks.
  const glm::vec3 wrist(pose.NodeTransform(hand.FindNode("wrist"))[3]);
  const glm::vec3 tip(pose.NodeTransform(hand.FindNode("index-finger-tip"))[3]);
  const glm::vec3 rest_tip(ModelPose(hand).NodeTransform(hand.FindNode("index-finger-tip"))[3]);
  EXPECT_LT(glm::length(tip - wrist), glm::length(rest_tip - wrist) - 0.02f);
}

TEST(ModelPose, PosedJointChangesOnlyNearbyPixels) {
  const GltfModel& hand = LeftHand();
  const CameraIntrinsics camera{500, 500, 159.5, 119.5, 320, 240};
  testing::Offscreen offscreen({320, 240});
  offscreen.renderer->SetCamera(camera, 0.05, 10);
  offscreen.renderer->SetLight(LightParams{});
  const auto gpu = offscreen.renderer->Upload(hand);
  const cv::Matx44d placement = PoseMatrix({0, -M_PI / 2, 0}, {0, 0.02, 0.5});
  const auto render = [&](const ModelPose& pose) {
    offscreen.renderer->BeginFrame(cv::Mat());
    offscreen.renderer->DrawModel(*gpu, pose, placement);
    offscreen.renderer->EndFrame();
    cv::Mat frame;
    offscreen.renderer->ReadColor(&frame);
    return frame;
  };
  ModelPose pose(hand);
  const cv::Mat rest = render(pose);
  BendChain(kIndexChain, {0.9f, 1.0f, 0.7f, 0.0f}, glm::vec3(0, 1, 0), &pose);
  const cv::Mat bent = render(pose);
  // Where the index finger's vertices project, before and after (grown by 3 px).
  const int node = MeshNode(hand);
  const GltfPrimitive& p = hand.meshes[0].primitives[0];
  const std::vector<int> index = SkinIndices(hand, kIndexChain);
  std::vector<cv::Point2f> finger;
  for (const auto& positions :
       {ModelPose(hand).SkinnedPositions(node, 0), pose.SkinnedPositions(node, 0)})
    for (size_t v = 0; v < positions.size(); ++v) {
      if (WeightOn(p, v, index) == 0) continue;
      const cv::Vec4d x = placement * cv::Vec4d(positions[v].x, positions[v].y, positions[v].z, 1);
      finger.emplace_back(camera.fx * x[0] / x[2] + camera.cx, camera.fy * x[1] / x[2] + camera.cy);
    }
  cv::Rect region = cv::boundingRect(finger);
  region = cv::Rect(region.x - 3, region.y - 3, region.width + 6, region.height + 6);
  cv::Mat changed;
  cv::absdiff(rest, bent, changed);
  cv::cvtColor(changed, changed, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(changed > 8), 200) << "bending the finger changed little";
  cv::Mat outside = changed.clone();
  outside(region & cv::Rect(0, 0, 320, 240)).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside > 8), 0) << "pixels changed away from the finger";
}

TEST(ModelPose, UnknownJointIsAnInputError) {
  ModelPose pose(LeftHand());
  EXPECT_THROW(pose.SetJointRotation("sixth-finger", glm::quat(1, 0, 0, 0)), Error);
  EXPECT_THROW(BendChain({"wrist", "no-such-joint"}, {0.1f, 0.1f}, glm::vec3(1, 0, 0), &pose),
               Error);
}

// Two nodes, the child offset by 1 along x; an animation drives the parent.
GltfModel AnimatedModel(Interpolation interpolation, AnimationPath path) {
  GltfModel model;
  model.path = "animated (built in code)";
  model.nodes.resize(2);
  model.nodes[0].name = "parent";
  model.nodes[0].children = {1};
  model.nodes[1].name = "child";
  model.nodes[1].parent = 0;
  model.nodes[1].translation = glm::vec3(1, 0, 0);
  model.roots = {0};
  GltfAnimationChannel channel;
  channel.node = 0;
  channel.path = path;
  channel.interpolation = interpolation;
  channel.times = {0, 2};
  const glm::quat quarter = glm::angleAxis(static_cast<float>(M_PI / 2), glm::vec3(0, 0, 1));
  const glm::vec4 a = path == AnimationPath::kRotation ? glm::vec4(0, 0, 0, 1) : glm::vec4(0);
  const glm::vec4 b = path == AnimationPath::kRotation
                          ? glm::vec4(quarter.x, quarter.y, quarter.z, quarter.w)
                          : glm::vec4(0, 4, 0, 0);
  if (interpolation == Interpolation::kCubicSpline)
    channel.values = {glm::vec4(0), a, glm::vec4(0), glm::vec4(0), b, glm::vec4(0)};
  else
    channel.values = {a, b};
  model.animations.push_back({"move", {channel}, 2.0f});
  return model;
}

TEST(ModelPose, AnimationsAreSampledAtTime) {
  const GltfModel linear = AnimatedModel(Interpolation::kLinear, AnimationPath::kTranslation);
  ModelPose pose(linear);
  pose.Animate(0, 0.5);
  EXPECT_NEAR(pose.NodeTransform(0)[3].y, 1.0, 1e-5);
  EXPECT_NEAR(pose.NodeTransform(1)[3].x, 1.0, 1e-5);  // the child follows its parent
  EXPECT_NEAR(pose.NodeTransform(1)[3].y, 1.0, 1e-5);
  pose.Animate(0, 2.5);  // wraps to 0.5
  EXPECT_NEAR(pose.NodeTransform(0)[3].y, 1.0, 1e-5);

  const GltfModel step = AnimatedModel(Interpolation::kStep, AnimationPath::kTranslation);
  ModelPose stepped(step);
  stepped.Animate(0, 1.9);
  EXPECT_NEAR(stepped.NodeTransform(0)[3].y, 0.0, 1e-6);

  // Cubic spline with zero tangents: smoothstep, 4 * (3 t^2 - 2 t^3) at t = 1/4.
  const GltfModel cubic = AnimatedModel(Interpolation::kCubicSpline, AnimationPath::kTranslation);
  ModelPose smooth(cubic);
  smooth.Animate(0, 0.5);
  EXPECT_NEAR(smooth.NodeTransform(0)[3].y, 4 * (3 / 16.0 - 2 / 64.0), 1e-5);

  const GltfModel rotating = AnimatedModel(Interpolation::kLinear, AnimationPath::kRotation);
  ModelPose turned(rotating);
  turned.Animate(0, 1.0);  // halfway: 45 degrees about z, so the child is at (cos, sin)
  EXPECT_NEAR(turned.NodeTransform(1)[3].x, std::sqrt(0.5), 1e-5);
  EXPECT_NEAR(turned.NodeTransform(1)[3].y, std::sqrt(0.5), 1e-5);
  EXPECT_THROW(turned.Animate(3, 0.0), Error);
}

TEST(ModelPose, OverridesComposeWithTheRestTransform) {
  GltfModel model = AnimatedModel(Interpolation::kLinear, AnimationPath::kTranslation);
  ModelPose pose(model);
  pose.SetJointRotation("parent", glm::angleAxis(static_cast<float>(M_PI / 2), glm::vec3(0, 0, 1)));
  EXPECT_NEAR(pose.NodeTransform(1)[3].x, 0.0, 1e-6);
  EXPECT_NEAR(pose.NodeTransform(1)[3].y, 1.0, 1e-6);
  pose.Reset();
  EXPECT_NEAR(pose.NodeTransform(1)[3].x, 1.0, 1e-6);
}

}  // namespace
}  // namespace handar
