// Picking the gesture hand of a frame and checking that its segmentation is good enough
// to make or match a template: shared by record-templates, classify and the live app.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace handar {

// The hand that gestures: the right hand when sides are known, else the largest.
// Returns nullptr when there is none.
const Hand* GestureHand(const std::vector<Hand>& hands);

// Why a hand is no good for a template, or nullopt when it is fine.
std::optional<std::string> PoorSegmentation(const Hand* hand, const cv::Size& frame);

}  // namespace handar
