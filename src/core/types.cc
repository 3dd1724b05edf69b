#include "core/types.h"

namespace handar {

std::string_view HandSideName(HandSide side) {
  switch (side) {
    case HandSide::kLeft:
      return "left";
    case HandSide::kRight:
      return "right";
    case HandSide::kUnknown:
      break;
  }
  return "unknown";
}

float RegionDepth::At(cv::Point2f p) const {
  if (distance.empty()) return 0;
  const cv::Point2f c = (p - origin) / cell;
  const int x = cvRound(c.x), y = cvRound(c.y);
  if (x < 0 || y < 0 || x >= distance.cols || y >= distance.rows) return 0;
  return distance.at<float>(y, x) * cell;
}

}  // namespace handar
