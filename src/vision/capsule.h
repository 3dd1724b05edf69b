// Filled capsules (a segment grown by a radius) in a mask: the skeleton of a hand (palm
// disc, fingers, forearm) as the still background and the hand's colour model use it.
#pragma once

#include <opencv2/core.hpp>

#include "core/types.h"

namespace handar {

// Sets to 255 the pixels of `mask` (CV_8UC1) within `radius` of the segment a-b.
void FillCapsule(cv::Point2f a, cv::Point2f b, float radius, cv::Mat* mask);

struct SkeletonRadii {
  double palm = 2;          // palm disc, palm radii
  double finger = 0.6;      // half-width of each finger, from the palm centre to beyond its tip
  double arm = 1.2;         // half-width of the forearm
  double arm_length = 20;   // length of the forearm from the palm centre
};

// The skeleton of `hand` (coordinates of the mask times `scale`, pixel centres mapped)
// filled into `mask`; its radii in palm radii. Fingers reach `radii.finger` beyond the tip,
// or beyond where a finger the border cuts leaves the frame.
void FillSkeleton(const Hand& hand, const SkeletonRadii& radii, float scale, cv::Mat* mask);

}  // namespace handar
