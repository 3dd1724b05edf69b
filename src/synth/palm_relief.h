// The skin of a bundled hand in the named pose "outstretched", seen from its palm side:
// per 1 mm cell of the hand frame's x-y plane (synth/hand_pose.h), the highest z of the
// skinned mesh, mm. What a flat palm plane misses: the thumb's and little finger's mounds
// stand well above the palm centre. Computed on the CPU from the model file (no GL), so
// any process can make it.
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "core/types.h"

namespace handar {

struct PalmRelief {
  // CV_32F; row r is y = y0 + r, column c is x = x0 + c (mm). Cells off the hand hold the
  // height of the nearest cell on it.
  cv::Mat height;
  double x0 = 0, y0 = 0;
  // The fingers of the pose in the hand frame (mm), thumb→little: knuckle (the
  // proximal phalanx's joint) and fingertip.
  std::array<cv::Point3d, 5> knuckles, tips;

  // The height at (x, y) of the hand frame (the nearest cell, clamped to the grid).
  float At(double x, double y) const;
};

// The relief of the bundled `side` hand (assets/models/generic-hand-<side>.glb).
PalmRelief MakePalmRelief(HandSide side);

}  // namespace handar
