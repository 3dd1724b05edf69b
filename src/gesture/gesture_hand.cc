#include "gesture/gesture_hand.h"

namespace handar {

const Hand* GestureHand(const std::vector<Hand>& hands) {
  const Hand* best = nullptr;
  for (const Hand& hand : hands) {
    if (hand.side == HandSide::kRight) return &hand;
    if (!best || hand.area > best->area) best = &hand;
  }
  return best;
}

std::optional<std::string> PoorSegmentation(const Hand* hand, const cv::Size& frame) {
  if (!hand) return "no hand found";
  const double frame_area = static_cast<double>(frame.area());
  if (hand->area > 0.6 * frame_area) return "skin covers most of the frame";
  if (hand->palm_radius < 0.03 * std::min(frame.width, frame.height))
    return "the hand is too small";
  const cv::Rect inside(0, 0, frame.width, frame.height);
  if ((hand->bbox & inside) == inside) return "the hand fills the whole frame";
  return std::nullopt;
}

}  // namespace handar
