// Synthetic 2D hand silhouettes with exact fingertip positions: a palm ellipse,
// capsule fingers and thumb, and a forearm to the image border, at any position,
// size and in-plane rotation, each finger extended or folded. The foundation's
// fingertip tests and benchmarks run on these; posed 3D renders come later (src/synth).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "core/types.h"

namespace handar {

struct SilhouetteSpec {
  cv::Size size{640, 480};
  cv::Point2d palm_center{320, 300};
  double palm_radius = 50;           // px; the other dimensions follow from it
  double rotation_deg = 0;           // 0: fingers up; positive turns the hand clockwise on screen
  HandSide side = HandSide::kRight;  // palm toward the camera: a right hand's thumb is on the right
  std::array<bool, 5> extended = {true, true, true, true, true};  // thumb→little
  std::array<double, 5> spread_deg = {0, 0, 0, 0, 0};  // extra angle per finger, toward the thumb
  bool forearm = true;
  double forearm_length = 0;  // palm radii below the wrist; 0: past the frame (a sleeve ends it)
};

struct SilhouetteTruth {
  std::vector<cv::Point2d> fingertips;  // extended fingers only, thumb→little
  std::vector<Finger> fingers;          // their names
  cv::Point2d palm_center;
  cv::Point2d wrist_direction;  // unit, image coordinates
};

// Draws the hand into `mask` (CV_8UC1, created at spec.size, 255 = hand) and returns
// the exact tips. Drawing is sub-pixel (1/16 px) so the truth holds to a fraction of
// a pixel. `mask` may already hold another hand: the new one is added.
SilhouetteTruth DrawHandSilhouette(const SilhouetteSpec& spec, cv::Mat* mask);

// A colour frame: `mask` painted with a skin tone (BGR) and per-pixel noise over
// `background` (resized to the mask). Deterministic for a given seed.
cv::Mat PaintSkin(const cv::Mat& mask, const cv::Mat& background, cv::Scalar skin_bgr,
                  double noise_sigma, uint64_t seed);

}  // namespace handar
