#include "vision/capsule.h"

#include <algorithm>
#include <cmath>

namespace handar {

void FillCapsule(cv::Point2f a, cv::Point2f b, float radius, cv::Mat* mask) {
  CV_Assert(mask->type() == CV_8UC1);
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - radius)));
  const int x1 = std::min(mask->cols - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - radius)));
  const int y1 = std::min(mask->rows - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + radius)));
  const cv::Point2f d = b - a;
  const float length2 = d.dot(d), r2 = radius * radius;
  for (int y = y0; y <= y1; ++y) {
    uint8_t* row = mask->ptr<uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      const cv::Point2f p(x - a.x, y - a.y);
      const float t = length2 > 0 ? std::clamp(p.dot(d) / length2, 0.0f, 1.0f) : 0.0f;
      const cv::Point2f q = p - t * d;
      if (q.dot(q) <= r2) row[x] = 255;
    }
  }
}

void FillSkeleton(const Hand& hand, const SkeletonRadii& radii, float scale, cv::Mat* mask) {
  const float r = hand.palm_radius;
  const auto at = [scale](cv::Point2f p) {
    return (p + cv::Point2f(0.5f, 0.5f)) * scale - cv::Point2f(0.5f, 0.5f);
  };
  const cv::Point2f palm = at(hand.palm_center);
  FillCapsule(palm, palm, static_cast<float>(radii.palm) * r * scale, mask);
  const auto finger = [&](cv::Point2f end) {
    const cv::Point2f d = end - hand.palm_center;
    const float n = std::hypot(d.x, d.y);
    if (n <= 0) return;
    const cv::Point2f beyond = end + d * (static_cast<float>(radii.finger) * r / n);
    FillCapsule(palm, at(beyond), static_cast<float>(radii.finger) * r * scale, mask);
  };
  for (const Fingertip& tip : hand.fingertips) finger(tip.position);
  // A finger the border cuts reaches at least to where it leaves the frame.
  for (int i = 0; i < hand.cut_fingers; ++i) finger(hand.cut_finger_ends[i]);
  const cv::Point2f arm =
      hand.palm_center + hand.wrist_direction * (static_cast<float>(radii.arm_length) * r);
  FillCapsule(palm, at(arm), static_cast<float>(radii.arm) * r * scale, mask);
}

}  // namespace handar
