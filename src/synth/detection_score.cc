#include "synth/detection_score.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace handar {
namespace {

double Distance(const cv::Point2d& a, const cv::Point2d& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t k = static_cast<size_t>(std::lround(q * static_cast<double>(values.size() - 1)));
  return values[std::min(k, values.size() - 1)];
}

}  // namespace

FrameScore ScoreFrame(const std::vector<Hand>& detected, const HandTruth& truth,
                      const CameraIntrinsics& camera, double gate_radii, double border_px) {
  FrameScore score;
  std::vector<size_t> wanted;
  for (size_t f = 0; f < 5; ++f) {
    const cv::Point2d& p = truth.fingertips_2d[f];
    const bool inside = p.x >= border_px && p.y >= border_px &&
                        p.x <= camera.width - 1 - border_px && p.y <= camera.height - 1 - border_px;
    if (truth.extended[f] && truth.visible[f] && inside) wanted.push_back(f);
  }
  score.expected = static_cast<int>(wanted.size());
  const Hand* hand = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (const Hand& h : detected) {
    const double d = Distance(cv::Point2d(h.palm_center), truth.palm_2d);
    if (d < 3 * h.palm_radius && d < best) best = d, hand = &h;
  }
  if (hand == nullptr) return score;
  score.hand_found = true;
  score.hand_index = static_cast<int>(hand - detected.data());
  score.palm_error_px = best;
  // Greedy matching, nearest pair first.
  struct Pair {
    double d;
    size_t truth, tip;
  };
  std::vector<Pair> pairs;
  for (size_t f : wanted)
    for (size_t k = 0; k < hand->fingertips.size(); ++k)
      pairs.push_back(
          {Distance(cv::Point2d(hand->fingertips[k].position), truth.fingertips_2d[f]), f, k});
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::array<bool, 5> truth_used{};
  std::vector<bool> tip_used(hand->fingertips.size(), false);
  const double gate = gate_radii * hand->palm_radius;
  for (const Pair& p : pairs) {
    if (p.d > gate || truth_used[p.truth] || tip_used[p.tip]) continue;
    truth_used[p.truth] = true;
    tip_used[p.tip] = true;
    ++score.matched;
    score.tip_errors_px.push_back(p.d);
    score.matched_id[p.truth] = hand->fingertips[p.tip].id;
    score.matched_truth[p.truth] = true;
    score.matched_position[p.truth] = cv::Point2d(hand->fingertips[p.tip].position);
  }
  score.spurious = static_cast<int>(std::count(tip_used.begin(), tip_used.end(), false));
  return score;
}

void SequenceScore::Add(const FrameScore& frame) {
  ++frames_;
  expected_ += frame.expected;
  matched_ += frame.matched;
  spurious_ += frame.spurious;
  if (frame.hand_found) {
    ++hands_found_;
    palm_errors_.push_back(frame.palm_error_px);
  }
  tip_errors_.insert(tip_errors_.end(), frame.tip_errors_px.begin(), frame.tip_errors_px.end());
  const int before = id_swaps_;
  for (size_t f = 0; f < 5; ++f) {
    const int id = frame.matched_id[f];
    if (id < 0) continue;
    if (last_id_[f] >= 0 && id != last_id_[f]) ++id_swaps_;
    last_id_[f] = id;
  }
  if (id_swaps_ > before) ++frames_with_swaps_;
}

double SequenceScore::TipErrorPercentile(double q) const { return Percentile(tip_errors_, q); }
double SequenceScore::PalmErrorPercentile(double q) const { return Percentile(palm_errors_, q); }

}  // namespace handar
