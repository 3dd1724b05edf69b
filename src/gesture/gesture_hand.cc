#include "gesture/gesture_hand.h"

#include <algorithm>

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
  return std::nullopt;
}

std::optional<std::string> MakeGestureInput(const std::vector<Hand>& hands, const cv::Mat& bgr,
                                            HandNormalizer* normalizer, GestureInput* input) {
  const Hand* hand = GestureHand(hands);
  auto why = PoorSegmentation(hand, bgr.size());
  if (why) {
    input->normalized.release();
    input->fingers = input->thumb = -1;
    input->solidity = -1;
    return why;
  }
  GestureInputOf(*hand, bgr, normalizer, input);
  return std::nullopt;
}

void GestureInputOf(const Hand& hand, const cv::Mat& bgr, HandNormalizer* normalizer,
                    GestureInput* input) {
  normalizer->Process(hand, bgr, &input->normalized);
  input->fingers = static_cast<int>(hand.gesture_fingertips.size());
  input->thumb = std::any_of(hand.gesture_fingertips.begin(), hand.gesture_fingertips.end(),
                             [](const Fingertip& t) { return t.finger == Finger::kThumb; });
  input->solidity = normalizer->Solidity(hand);
}

}  // namespace handar
