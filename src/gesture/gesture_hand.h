// Picking the gesture hand of a frame, checking that its segmentation is good enough to
// make or match a template, and turning it into what a template is compared with: one
// sequence shared by record-templates, classify, the evaluations and the live app.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "gesture/hand_template.h"

namespace handar {

// The hand that gestures: the right hand when sides are known, else the largest.
// Returns nullptr when there is none.
const Hand* GestureHand(const std::vector<Hand>& hands);

// Why a hand is no good for a template, or nullopt when it is fine.
std::optional<std::string> PoorSegmentation(const Hand* hand, const cv::Size& frame);

// A frame's gesture hand as templates see it.
struct GestureInput {
  cv::Mat normalized;    // HandNormalizer image; empty when there is no usable hand
  int fingers = -1;      // extended fingers found (Hand::gesture_fingertips), -1 unknown
  int thumb = -1;        // 1: the thumb is among them (finger identity), 0: not, -1 unknown
  double solidity = -1;  // outline area over its convex hull's (HandNormalizer), -1 unknown
};

// `hand` (found in `bgr`) as templates see it, without the checks of MakeGestureInput.
void GestureInputOf(const Hand& hand, const cv::Mat& bgr, HandNormalizer* normalizer,
                    GestureInput* input);

// The gesture hand among `hands` (found in `bgr`), checked and normalised into `input`.
// Returns why there is no usable hand (input then empty), or nullopt.
std::optional<std::string> MakeGestureInput(const std::vector<Hand>& hands, const cv::Mat& bgr,
                                            HandNormalizer* normalizer, GestureInput* input);

}  // namespace handar
