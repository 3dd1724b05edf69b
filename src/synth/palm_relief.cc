#include "synth/palm_relief.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "render/gltf_model.h"
#include "render/model_pose.h"
#include "synth/hand_pose.h"

namespace handar {

float PalmRelief::At(double x, double y) const {
  const int c = std::clamp(static_cast<int>(std::lround(x - x0)), 0, height.cols - 1);
  const int r = std::clamp(static_cast<int>(std::lround(y - y0)), 0, height.rows - 1);
  return height.at<float>(r, c);
}

PalmRelief MakePalmRelief(HandSide side) {
  const GltfModel model = LoadGltf(HandModelPath(side));
  const HandRig rig(model, side);
  ModelPose pose(model);
  const HandShape& shape = FindNamedPose("outstretched").shape;
  rig.Apply(shape, &pose);
  const cv::Matx44d& to_hand = rig.model_to_hand();
  // Every triangle of the skinned mesh in the hand frame.
  std::vector<cv::Point3f> corners;
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    const GltfNode& node = model.nodes[n];
    if (node.mesh < 0) continue;
    const GltfMesh& mesh = model.meshes[static_cast<size_t>(node.mesh)];
    for (size_t k = 0; k < mesh.primitives.size(); ++k) {
      const GltfPrimitive& p = mesh.primitives[k];
      const std::vector<glm::vec3> skinned =
          pose.SkinnedPositions(static_cast<int>(n), static_cast<int>(k));
      const size_t count = p.indices.empty() ? skinned.size() : p.indices.size();
      for (size_t i = 0; i + 2 < count; i += 3)
        for (size_t j = 0; j < 3; ++j) {
          const glm::vec3& v = skinned[p.indices.empty() ? i + j : p.indices[i + j]];
          const cv::Vec4d h = to_hand * cv::Vec4d(v.x, v.y, v.z, 1);
          corners.emplace_back(static_cast<float>(h[0]), static_cast<float>(h[1]),
                               static_cast<float>(h[2]));
        }
    }
  }
  PalmRelief relief;
  relief.tips = rig.Fingertips(shape);
  const std::vector<cv::Point3d> joints = rig.Joints(shape);
  size_t finger = 0;
  for (size_t j = 0; j < joints.size() && finger < 5; ++j)
    if (rig.JointNames()[j].find("phalanx-proximal") != std::string::npos)
      relief.knuckles[finger++] = joints[j];
  float x_lo = 1e9f, x_hi = -1e9f, y_lo = 1e9f, y_hi = -1e9f;
  for (const cv::Point3f& c : corners)
    x_lo = std::min(x_lo, c.x), x_hi = std::max(x_hi, c.x), y_lo = std::min(y_lo, c.y),
    y_hi = std::max(y_hi, c.y);
  relief.x0 = std::floor(x_lo) - 1;
  relief.y0 = std::floor(y_lo) - 1;
  const int cols = static_cast<int>(std::ceil(x_hi - relief.x0)) + 2;
  const int rows = static_cast<int>(std::ceil(y_hi - relief.y0)) + 2;
  cv::Mat top(rows, cols, CV_32F, cv::Scalar(-1e9f));
  // The highest surface over each cell centre: barycentric interpolation per triangle.
  for (size_t i = 0; i + 2 < corners.size(); i += 3) {
    const cv::Point3f a = corners[i], b = corners[i + 1], c = corners[i + 2];
    const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (std::abs(area) < 1e-9) continue;
    const int c0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}) - relief.x0)));
    const int c1 = std::min(cols - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}) - relief.x0)));
    const int r0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}) - relief.y0)));
    const int r1 = std::min(rows - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}) - relief.y0)));
    for (int r = r0; r <= r1; ++r)
      for (int col = c0; col <= c1; ++col) {
        const double x = relief.x0 + col, y = relief.y0 + r;
        const double wa = ((b.x - x) * (c.y - y) - (c.x - x) * (b.y - y)) / area;
        const double wb = ((c.x - x) * (a.y - y) - (a.x - x) * (c.y - y)) / area;
        const double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const float z = static_cast<float>(wa * a.z + wb * b.z + wc * c.z);
        float& t = top.at<float>(r, col);
        t = std::max(t, z);
      }
  }
  cv::Mat on_hand;  // 255 where the mesh covers the cell
  cv::compare(top, -1e8f, on_hand, cv::CMP_GT);
  // Off the hand: the height of the nearest cell on it.
  cv::Mat off, distance, labels;
  cv::bitwise_not(on_hand, off);
  cv::distanceTransform(off, distance, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  std::vector<float> label_height(static_cast<size_t>(rows * cols + 1), 0.0f);
  for (int r = 0; r < rows; ++r)
    for (int col = 0; col < cols; ++col)
      if (on_hand.at<uchar>(r, col))
        label_height[static_cast<size_t>(labels.at<int>(r, col))] = top.at<float>(r, col);
  relief.height = top;
  for (int r = 0; r < rows; ++r)
    for (int col = 0; col < cols; ++col)
      if (!on_hand.at<uchar>(r, col))
        relief.height.at<float>(r, col) = label_height[static_cast<size_t>(labels.at<int>(r, col))];
  return relief;
}

}  // namespace handar
