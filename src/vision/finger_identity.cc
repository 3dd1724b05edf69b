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

// Assigns fingers 1..4 (index..little) to `angles` (already in thumb→little order,
// positive toward the thumb) keeping order, minimising the distance to typical angles.
void NameInOrder(const std::vector<float>& angles, int first_finger, std::vector<Finger>* names) {
  const int n = static_cast<int>(angles.size());
  const int slots = 5 - first_finger;
  // cost[i][s]: best cost placing tips 0..i-1 in slots 0..s-1 (tip i-1 at slot < s).
  std::vector<std::vector<float>> cost(n + 1, std::vector<float>(slots + 1, 1e30f));
  std::vector<std::vector<int>> choice(n + 1, std::vector<int>(slots + 1, -1));
  for (int s = 0; s <= slots; ++s) cost[0][s] = 0;
  for (int i = 1; i <= n; ++i)
    for (int s = i; s <= slots; ++s) {
      const float place = cost[i - 1][s - 1] +
                          std::abs(angles[i - 1] - kTypicalAngleDeg[first_finger + s - 1]);
      cost[i][s] = cost[i][s - 1];
      choice[i][s] = choice[i][s - 1];
      if (place < cost[i][s]) cost[i][s] = place, choice[i][s] = s - 1;
    }
  names->assign(n, Finger::kUnknown);
  for (int i = n, s = slots; i > 0; --i) {
    const int slot = choice[i][s];
    (*names)[i - 1] = static_cast<Finger>(first_finger + slot);
    s = slot;
  }
}

}  // namespace

FingerIdentifier::FingerIdentifier(const FingerIdentityParams& params) : params_(params) {
  ValidateParams(params_, "identity");
}

float FingerIdentifier::IdentifyFingers(Hand* hand) const {
  std::vector<Fingertip>& tips = hand->fingertips;
  const int n = static_cast<int>(tips.size());
  if (n == 0) return 0;
  const cv::Point2f up = -hand->wrist_direction;
  const cv::Point2f right(-up.y, up.x);  // image-right of the axis when "up" is screen-up
  std::vector<float> angle(n), height(n);
  for (int i = 0; i < n; ++i) {
    const cv::Point2f d = tips[i].position - hand->palm_center;
    height[i] = d.x * up.x + d.y * up.y;
    angle[i] = std::atan2(d.x * right.x + d.y * right.y, height[i]) * kRadToDeg;
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return angle[a] > angle[b]; });

  // Thumb: an end of the angular order, set apart from its neighbour by a gap, and
  // low: its tip rises above the palm centre by at most thumb_max_height of the
  // highest tip (a little more when far to the side). A little finger beside a gap
  // (a folded ring finger) is higher. With five fingers one end must be the thumb.
  int thumb_end = -1;  // 0: the most positive end, 1: the most negative end
  if (n == 1) {
    if (std::abs(angle[order[0]]) > params_.thumb_min_angle_deg) thumb_end = angle[order[0]] > 0 ? 0 : 1;
  } else {
    const float top = std::max(1e-3f, *std::max_element(height.begin(), height.end()));
    float best_score = -1e30f;
    for (int end = 0; end < 2; ++end) {
      const int tip = end == 0 ? order[0] : order[n - 1];
      const int neighbour = end == 0 ? order[1] : order[n - 2];
      const float gap = std::abs(angle[tip] - angle[neighbour]);
      const float relative = height[tip] / top, side = std::abs(angle[tip]);
      const bool low = relative <= params_.thumb_max_height ||
                       (relative <= params_.thumb_side_height && side >= params_.thumb_min_angle_deg);
      if (gap < params_.thumb_min_gap_deg || (n < 5 && !low)) continue;
      const float score = gap + 0.5f * side + 60.0f * (1 - relative);
      if (score > best_score) best_score = score, thumb_end = end;
    }
  }
  // Order thumb→little: start from the thumb's end, or the positive end if unknown.
  if (thumb_end == 1) std::reverse(order.begin(), order.end());
  std::vector<Fingertip> ordered(n);
  std::vector<float> signed_angle(n);
  const float sign = thumb_end == 1 ? -1.0f : 1.0f;
  for (int i = 0; i < n; ++i) {
    ordered[i] = tips[order[i]];
    signed_angle[i] = sign * angle[order[i]];
  }
  if (thumb_end >= 0) {
    ordered[0].finger = Finger::kThumb;
    std::vector<Finger> names;
    NameInOrder(std::vector<float>(signed_angle.begin() + 1, signed_angle.end()), 1, &names);
    for (int i = 1; i < n; ++i) ordered[i].finger = names[i - 1];
  }
  tips = std::move(ordered);
  if (thumb_end < 0) return 0;
  const cv::Point2f d = tips[0].position - hand->palm_center;
  const float lateral = d.x * right.x + d.y * right.y;
  return lateral == 0 ? 1e-3f : lateral;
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
    const float lateral = IdentifyFingers(&hand);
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
