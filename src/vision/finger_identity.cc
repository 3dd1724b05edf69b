#include "vision/finger_identity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace handar {
namespace {

constexpr float kRadToDeg = static_cast<float>(180.0 / M_PI);

// Typical angle of each finger from the hand axis with the thumb on the positive side.
constexpr std::array<float, 5> kTypicalAngleDeg = {70, 25, 5, -12, -30};

HandSide Opposite(HandSide s) {
  return s == HandSide::kLeft ? HandSide::kRight
                              : (s == HandSide::kRight ? HandSide::kLeft : HandSide::kUnknown);
}

// Names the tips after the thumb index..little, keeping their order (thumb→little,
// angles positive toward the thumb) and minimising the distance to typical angles.
// Needs at most four tips. Small fixed tables: no allocation per frame.
void NameInOrder(const float* angles, int n, Fingertip* tips) {
  constexpr int kSlots = 4;
  // cost[i][s]: best cost of placing tips 0..i-1 in slots 0..s-1; choice: slot of tip i-1.
  std::array<std::array<float, kSlots + 1>, kSlots + 1> cost;
  std::array<std::array<int, kSlots + 1>, kSlots + 1> choice;
  for (auto& row : cost) row.fill(1e30f);
  for (auto& row : choice) row.fill(-1);
  cost[0].fill(0);
  for (int i = 1; i <= n; ++i)
    for (int s = i; s <= kSlots; ++s) {
      const float place = cost[i - 1][s - 1] + std::abs(angles[i - 1] - kTypicalAngleDeg[s]);
      cost[i][s] = cost[i][s - 1];
      choice[i][s] = choice[i][s - 1];
      if (place < cost[i][s]) cost[i][s] = place, choice[i][s] = s - 1;
    }
  for (int i = n, s = kSlots; i > 0; --i) {
    s = choice[i][s];
    tips[i - 1].finger = static_cast<Finger>(1 + s);
  }
}

}  // namespace

FingerIdentifier::FingerIdentifier(const FingerIdentityParams& params) : params_(params) {
  ValidateParams(params_, "identity");
}

float FingerIdentifier::IdentifyFingers(const Hand& hand, std::vector<Fingertip>* tip_list) const {
  std::vector<Fingertip>& tips = *tip_list;
  const int n = std::min<int>(tips.size(), kMaxFingertips);
  tips.resize(n);
  if (n == 0) return 0;
  const cv::Point2f up = -hand.wrist_direction;
  const cv::Point2f right(-up.y, up.x);  // image-right of the axis when "up" is screen-up
  // Sort by angle about the palm centre, most positive (image-right of the axis) first.
  std::array<float, kMaxFingertips> angle{}, height{}, width{};
  for (int i = 0; i < n; ++i) {
    const cv::Point2f d = tips[i].position - hand.palm_center;
    width[i] = tips[i].near_border ? 0 : tips[i].width;  // a finger the border cuts: unknown
    height[i] = d.x * up.x + d.y * up.y;
    angle[i] = std::atan2(d.x * right.x + d.y * right.y, height[i]) * kRadToDeg;
  }
  std::array<int, kMaxFingertips> order{};
  for (int i = 0; i < n; ++i) {  // insertion sort: at most kMaxFingertips entries
    int j = i;
    for (; j > 0 && angle[order[j - 1]] < angle[i]; --j) order[j] = order[j - 1];
    order[j] = i;
  }

  // More tips than fingers: a joined patch of background put the rest there. The five
  // of least angular span are the hand's (the spurious ones lie beyond its fan).
  int n_kept = n;
  if (n > 5) {
    int best = 0;
    for (int w = 1; w + 5 <= n; ++w)
      if (angle[order[w]] - angle[order[w + 4]] < angle[order[best]] - angle[order[best + 4]])
        best = w;
    std::copy(order.begin() + best, order.begin() + best + 5, order.begin());
    n_kept = 5;
  }
  const bool widths = hand.palm_radius >= params_.thumb_width_min_radius;
  const int thumb_end = FindThumbEnd(angle.data(), height.data(), widths ? width.data() : nullptr,
                                     order.data(), n_kept);
  // Order thumb→little: start from the thumb's end, or the positive end if unknown.
  if (thumb_end == 1) std::reverse(order.begin(), order.begin() + n_kept);
  std::array<Fingertip, kMaxFingertips> ordered;
  std::array<float, kMaxFingertips> toward_thumb{};
  for (int i = 0; i < n_kept; ++i) {
    ordered[i] = tips[order[i]];
    ordered[i].finger = Finger::kUnknown;
    toward_thumb[i] = (thumb_end == 1 ? -1.0f : 1.0f) * angle[order[i]];
  }
  std::copy(ordered.begin(), ordered.begin() + n_kept, tips.begin());
  tips.resize(n_kept);
  if (thumb_end < 0) return 0;
  tips[0].finger = Finger::kThumb;
  NameInOrder(toward_thumb.data() + 1, n_kept - 1, tips.data() + 1);
  const cv::Point2f d = tips[0].position - hand.palm_center;
  const float lateral = d.x * right.x + d.y * right.y;
  return lateral == 0 ? 1e-3f : lateral;
}

int FingerIdentifier::FindThumbEnd(const float* angle, const float* height, const float* width,
                                   const int* order, int n) const {
  // Thumb: an end of the angular order, set apart from its neighbour by a gap, and
  // low: its tip rises above the palm centre by at most thumb_max_height of the
  // highest tip (a little more when far to the side). A little finger beside a gap
  // (a folded ring finger) is higher. With five fingers one end must be the thumb, and no
  // finger is folded to open a gap beside the little finger: the height is left out
  // there, as a hand tilted about its axis can hold the little fingertip lower.
  if (n == 1)
    return std::abs(angle[order[0]]) > params_.thumb_min_angle_deg ? (angle[order[0]] > 0 ? 0 : 1)
                                                                   : -1;
  if (n == 5 && width && params_.thumb_width_ratio > 0) {
    const float first = width[order[0]], last = width[order[n - 1]];
    const float ratio = static_cast<float>(params_.thumb_width_ratio);
    if (first > 0 && last > 0 && first >= ratio * last) return 0;
    if (first > 0 && last > 0 && last >= ratio * first) return 1;
  }
  const float top = std::max(1e-3f, *std::max_element(height, height + n));
  const bool weigh_height = n < 5;  // fewer than five tips: a folded finger may open a gap
  int thumb_end = -1;
  float best_score = -1e30f;
  for (int end = 0; end < 2; ++end) {
    const int tip = end == 0 ? order[0] : order[n - 1];
    const int neighbour = end == 0 ? order[1] : order[n - 2];
    const float gap = std::abs(angle[tip] - angle[neighbour]);
    const float relative = height[tip] / top, side = std::abs(angle[tip]);
    const bool low = relative <= params_.thumb_max_height ||
                     (relative <= params_.thumb_side_height && side >= params_.thumb_min_angle_deg);
    if (gap < params_.thumb_min_gap_deg || (weigh_height && !low)) continue;
    const float score = gap + 0.5f * side + (weigh_height ? 60.0f * (1 - relative) : 0.0f);
    if (score > best_score) best_score = score, thumb_end = end;
  }
  return thumb_end;
}

HandSide FingerIdentifier::SideFromThumb(float thumb_lateral) const {
  if (thumb_lateral == 0) return HandSide::kUnknown;
  // A right hand showing its palm, fingers up, has its thumb on the image right.
  bool right = thumb_lateral > 0;
  if (!params_.palm_faces_camera) right = !right;
  if (params_.mirrored) right = !right;
  return right ? HandSide::kRight : HandSide::kLeft;
}

void FingerIdentifier::Process(std::vector<Hand>* hands) const {
  for (Hand& hand : *hands) {
    const float lateral = IdentifyFingers(hand, &hand.fingertips);
    hand.side = SideFromThumb(lateral);
    hand.side_confidence = lateral == 0 ? 0.0f : 1.0f;
  }
  if (hands->size() != 2) return;
  Hand& a = (*hands)[0];
  Hand& b = (*hands)[1];
  if (a.side != HandSide::kUnknown && b.side == a.side) {
    // Two hands cannot be the same side: the one with fewer fingers seen yields.
    Hand& weaker = a.fingertips.size() < b.fingertips.size() ? a : b;
    const Hand& stronger = &weaker == &a ? b : a;
    weaker.side = Opposite(stronger.side);
    weaker.side_confidence = 0.5f;
  } else if (a.side != b.side && (a.side == HandSide::kUnknown || b.side == HandSide::kUnknown)) {
    Hand& unknown = a.side == HandSide::kUnknown ? a : b;
    const Hand& known = &unknown == &a ? b : a;
    unknown.side = Opposite(known.side);
    unknown.side_confidence = 0.5f;
  } else if (a.side == HandSide::kUnknown) {
    const bool a_on_right = a.palm_center.x > b.palm_center.x;
    const bool left_on_right = params_.left_hand_image_side == "right";
    a.side = (a_on_right == left_on_right) ? HandSide::kLeft : HandSide::kRight;
    b.side = Opposite(a.side);
    a.side_confidence = b.side_confidence = 0.25f;
  }
}

}  // namespace handar
