#include "vision/fingertip_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace handar {
namespace {

float Distance(cv::Point2f a, cv::Point2f b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

FingertipTracker::FingertipTracker(const FingertipTrackerParams& params) : params_(params) {
  ValidateParams(params_, "tracker");
  tracks_.reserve(2 * kMaxTips);
}

void FingertipTracker::Reset() { tracks_.clear(); }

void FingertipTracker::Restart() {
  tracks_.clear();
  next_id_ = 0;
}

void FingertipTracker::Assign(const Hand& hand, std::array<int, kMaxTips>* match) const {
  // Exhaustive search over injective assignments (at most a few thousand for 5 tips):
  // each tip takes a free track or none; an unmatched tip or track costs the bound,
  // so a pair is only matched when its displacement is below it.
  const int tips = std::min<int>(hand.fingertips.size(), kMaxTips);
  const int tracks = static_cast<int>(tracks_.size());
  const float bound = static_cast<float>(params_.max_displacement) * hand.palm_radius;
  float cost[kMaxTips][2 * kMaxTips];
  for (int k = 0; k < tips; ++k)
    for (int j = 0; j < tracks; ++j)
      cost[k][j] = Distance(hand.fingertips[k].position - hand.palm_center, tracks_[j].relative);

  std::array<int, kMaxTips> current{};
  // Start from "nothing matched" so the search prunes from its first branch.
  match->fill(-1);
  float best = bound * static_cast<float>(tips + tracks);
  uint32_t used = 0;
  auto search = [&](auto&& self, int k, float sum, int matched) -> void {
    if (sum >= best) return;
    if (k == tips) {
      const float total = sum + bound * (tracks - matched);
      if (total < best) best = total, *match = current;
      return;
    }
    current[k] = -1;
    self(self, k + 1, sum + bound, matched);
    for (int j = 0; j < tracks; ++j) {
      if ((used >> j) & 1u || cost[k][j] >= bound) continue;
      used |= 1u << j;
      current[k] = j;
      self(self, k + 1, sum + cost[k][j], matched + 1);
      used &= ~(1u << j);
    }
  };
  search(search, 0, 0.0f, 0);
}

void FingertipTracker::Process(double t, Hand* hand) {
  const int tips = std::min<int>(hand->fingertips.size(), kMaxTips);
  hand->fingertips.resize(tips);
  std::array<int, kMaxTips> match{};
  match.fill(-1);
  Assign(*hand, &match);

  std::array<bool, 2 * kMaxTips> matched{};
  for (int k = 0; k < tips; ++k) {
    Fingertip& tip = hand->fingertips[k];
    if (match[k] < 0) {  // birth
      if (tracks_.size() >= 2 * kMaxTips) continue;
      tracks_.push_back({next_id_++,
                         {},
                         0,
                         OneEuroFilter(params_.one_euro()),
                         OneEuroFilter(params_.one_euro())});
      match[k] = static_cast<int>(tracks_.size()) - 1;
    }
    Track& track = tracks_[match[k]];
    matched[match[k]] = true;
    track.relative = tip.position - hand->palm_center;
    track.missed = 0;
    tip.id = track.id;
    tip.position = cv::Point2f(static_cast<float>(track.x.Filter(tip.position.x, t)),
                               static_cast<float>(track.y.Filter(tip.position.y, t)));
  }
  // Deaths: tracks unseen for too long. Erase from the back to keep `matched` valid.
  for (int j = static_cast<int>(tracks_.size()) - 1; j >= 0; --j) {
    if (matched[j]) continue;
    if (++tracks_[j].missed > params_.max_missed_frames) tracks_.erase(tracks_.begin() + j);
  }
}

HandTracker::HandTracker(const FingertipTrackerParams& params) : params_(params) {
  ValidateParams(params_, "tracker");
  for (int k = 0; k < 2; ++k)
    hands_.push_back({{}, 0, HandSide::kUnknown, FingertipTracker(params_), false});
}

void HandTracker::Reset() { live_ = 0; }

void HandTracker::Process(double t, std::vector<Hand>* hands) {
  for (size_t k = 0; k < live_; ++k) hands_[k].seen = false;
  for (Hand& hand : *hands) {
    TrackedHand* best = nullptr;
    float best_distance = std::numeric_limits<float>::infinity();
    for (size_t k = 0; k < live_; ++k) {
      TrackedHand& h = hands_[k];
      if (h.seen) continue;
      if (hand.side != HandSide::kUnknown && h.side != HandSide::kUnknown && h.side != hand.side)
        continue;
      const float d = Distance(h.palm_center, hand.palm_center);
      if (d < best_distance &&
          d < params_.hand_max_jump * std::max(h.palm_radius, hand.palm_radius))
        best = &h, best_distance = d;
    }
    if (!best) {  // a new hand, in the first free slot
      if (live_ == hands_.size())
        hands_.push_back({{}, 0, HandSide::kUnknown, FingertipTracker(params_), false});
      best = &hands_[live_++];
      best->side = hand.side;
      best->fingertips.Restart();
    }
    best->seen = true;
    best->palm_center = hand.palm_center;
    best->palm_radius = hand.palm_radius;
    if (hand.side != HandSide::kUnknown) best->side = hand.side;
    best->fingertips.Process(t, &hand);
  }
  // Lost hands end: the seen ones close up in their order, the free slots go behind them.
  size_t kept = 0;
  for (size_t k = 0; k < live_; ++k)
    if (hands_[k].seen) {
      if (k != kept) std::swap(hands_[k], hands_[kept]);
      ++kept;
    }
  live_ = kept;
}

}  // namespace handar
