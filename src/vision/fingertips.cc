#include "vision/fingertips.h"

#include <algorithm>
#include <cmath>

#include "vision/skin_segmenter.h"

namespace handar {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

float Dot(cv::Point2f a, cv::Point2f b) { return a.x * b.x + a.y * b.y; }
float Length(cv::Point2f a) { return std::hypot(a.x, a.y); }
float Length2(cv::Point2f a) { return a.x * a.x + a.y * a.y; }
cv::Point2f Normalized(cv::Point2f v) {
  const float n = Length(v);
  return n > 1e-6f ? v / n : cv::Point2f(0, -1);
}

// Sub-pixel extreme of the outline along `axis`, among the contour points within
// `half` of `index` (and within `radius` of `near`): the mean of those within half a
// pixel of the extreme, pushed half a pixel out because contour points are the centres
// of boundary pixels. The apex of a round tip, the middle of a flat one.
bool ExtremeAlong(const std::vector<cv::Point>& c, int index, int half, cv::Point2f axis,
                  cv::Point2f near, float radius, cv::Point2f* extreme) {
  const int n = static_cast<int>(c.size());
  const float radius2 = radius * radius;
  auto usable = [&](cv::Point p) { return Length2(cv::Point2f(p) - near) <= radius2; };
  float top = -1e30f;
  for (int k = -half; k <= half; ++k) {
    const cv::Point p = c[(index + k + n) % n];
    if (usable(p)) top = std::max(top, Dot(p, axis));
  }
  cv::Point2f sum(0, 0);
  int count = 0;
  for (int k = -half; k <= half; ++k) {
    const cv::Point p = c[(index + k + n) % n];
    if (usable(p) && Dot(p, axis) >= top - 0.5f) sum += cv::Point2f(p), ++count;
  }
  if (count == 0) return false;
  *extreme = sum / count + 0.5f * axis;
  return true;
}

}  // namespace

FingertipDetector::FingertipDetector(const FingertipParams& params) : params_(params) {
  ValidateParams(params_, "fingertips");
}

void FingertipDetector::Process(const cv::Mat& region, const cv::Size& frame, const Hand& hand,
                                std::vector<Fingertip>* tips) {
  tips->clear();
  widest_hidden_ = 0;
  const int n = static_cast<int>(hand.contour.size());
  const int step = std::clamp(static_cast<int>(std::lround(params_.l_fraction * hand.palm_radius)),
                              3, std::max(3, n / 8));
  cut_fingers_ = 0;
  if (n < 4 * step) return;
  tips_.clear();
  cut_.clear();
  // Two scales: l finds single fingers; a longer l also finds the blunt top of fingers
  // held together, which is too wide to be sharp at the short step. The base scale
  // runs last so curvature() shows it.
  const int wide_step = static_cast<int>(std::lround(params_.wide_scale * step));
  // A finger the frame cuts shows no tip: its peak is the corner where its outline meets
  // the border, and the extreme along its axis lies in the border band.
  const float margin = BorderMargin(frame);
  auto in_band = [&](cv::Point2f p) {
    return p.x < margin - 0.5f || p.y < margin - 0.5f || p.x > frame.width - 0.5f - margin ||
           p.y > frame.height - 0.5f - margin;
  };
  for (int s : {wide_step, step}) {
    if (s > n / 6) continue;
    FindPeaks(frame, hand, s);
    for (int index : peaks_) {
      Fingertip tip = Refine(hand, index, s);
      tip.position = PreciseTip(region, hand, tip);
      if (!params_.keep_cut_fingers && in_band(tip.position)) {
        cut_.push_back(tip.position);
        continue;
      }
      tip.width = MeasureWidth(region, hand, tip);
      const float reach = static_cast<float>(params_.finger_width) * hand.palm_radius;
      tip.near_border = tip.position.x < reach || tip.position.y < reach ||
                        tip.position.x >= frame.width - 1 - reach ||
                        tip.position.y >= frame.height - 1 - reach;
      tips_.push_back(tip);
    }
  }
  Merge(hand);
  if (params_.split_touching) {
    SplitTouching(hand, step);
    FindFusedNeighbours(region, hand, step);
  }
  Merge(hand);
  DropCurled(region, hand);
  // The cut fingers, one per finger: both scales find each (one may find its tip just
  // outside the band: then it is that tip), and the two sides of a cut finger may be found
  // apart.
  const float merge = static_cast<float>(params_.merge_distance) * hand.palm_radius;
  for (size_t i = 0; i < cut_.size() && cut_fingers_ < static_cast<int>(cut_ends_.size()); ++i) {
    bool seen = false;
    for (int j = 0; j < cut_fingers_ && !seen; ++j) seen = Length(cut_[i] - cut_ends_[j]) < merge;
    for (const Fingertip& tip : tips_) seen = seen || Length(cut_[i] - tip.position) < merge;
    if (!seen) cut_ends_[cut_fingers_++] = cut_[i];
  }
  *tips = tips_;
}

float FingertipDetector::BorderMargin(const cv::Size& frame) const {
  return static_cast<float>(params_.border_margin * FrameScale(frame.height));
}

void FingertipDetector::FindPeaks(const cv::Size& frame, const Hand& hand, int step) {
  const std::vector<cv::Point>& c = hand.contour;
  const int n = static_cast<int>(c.size());
  const float cos_peak = static_cast<float>(std::cos(params_.max_angle_deg * kDegToRad));
  const float cos_wrist = static_cast<float>(std::cos(params_.wrist_exclusion_deg * kDegToRad));
  const float min_distance = static_cast<float>(params_.min_tip_distance) * hand.palm_radius;
  const float margin = BorderMargin(frame);
  curvature_.resize(n);
  std::vector<uint8_t>& candidate = candidate_;
  candidate.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const cv::Point2f p = c[i];
    const cv::Point2f v1 = cv::Point2f(c[(i - step + n) % n]) - p;
    const cv::Point2f v2 = cv::Point2f(c[(i + step) % n]) - p;
    const float cosine = Dot(v1, v2) / std::max(1e-6f, Length(v1) * Length(v2));
    curvature_[i] = cosine;
    // With the contour in positive orientation, a peak turns one way, a valley the other.
    const bool convex = v1.x * v2.y - v1.y * v2.x < 0;
    const cv::Point2f from_palm = p - hand.palm_center;
    const float distance = Length(from_palm);
    const bool on_border =
        p.x < margin || p.y < margin || p.x >= frame.width - margin || p.y >= frame.height - margin;
    const float toward_wrist = Dot(from_palm, hand.wrist_direction);
    const bool peak = cosine > cos_peak && convex && distance > min_distance && !on_border;
    candidate[i] = peak && toward_wrist < cos_wrist * distance;
    if (peak && !candidate[i])
      widest_hidden_ =
          std::max(widest_hidden_,
                   static_cast<float>(std::acos(std::clamp(toward_wrist / distance, -1.0f, 1.0f)) /
                                      kDegToRad));
  }
  // One peak per run of candidates: the point farthest from the palm centre.
  peaks_.clear();
  const int start =
      static_cast<int>(std::find(candidate.begin(), candidate.end(), 0) - candidate.begin());
  if (start == n) return;  // every point a candidate: not a hand
  int best = -1;
  float best_distance = 0;
  for (int k = 1; k <= n; ++k) {
    const int i = (start + k) % n;
    if (candidate[i]) {
      const float d = Length(cv::Point2f(c[i]) - hand.palm_center);
      if (best < 0 || d > best_distance) best = i, best_distance = d;
    } else if (best >= 0) {
      peaks_.push_back(best);
      best = -1;
    }
  }
}

Fingertip FingertipDetector::Refine(const Hand& hand, int index, int step) const {
  const std::vector<cv::Point>& c = hand.contour;
  const int n = static_cast<int>(c.size());
  const cv::Point2f base =
      (cv::Point2f(c[(index - step + n) % n]) + cv::Point2f(c[(index + step) % n])) * 0.5f;
  // The coarse axis, from the midpoint of the points l away toward the peak: good
  // enough to order, split and step along fingers; PreciseTip measures the true one.
  Fingertip tip;
  tip.direction = Normalized(cv::Point2f(c[index]) - base);
  ExtremeAlong(c, index, std::max(2, step / 2), tip.direction, c[index], 1e30f, &tip.position);
  tip.contour_index = index;
  return tip;
}

cv::Point2f FingertipDetector::PreciseTip(const cv::Mat& region, const Hand& hand,
                                          const Fingertip& tip) const {
  // The finger's own axis, the line fitted through the middles of five cross-sections
  // from half a width to 1.5 widths below the tip, does not depend on where on the tip
  // the peak was found, and one noisy edge pixel moves it little. The tip is the mean
  // of the outline points within half a pixel of the extreme along that axis. Kept
  // only where every section crosses a single finger.
  const float width = std::max(3.0f, static_cast<float>(params_.finger_width) * hand.palm_radius);
  constexpr int kSections = 5;
  cv::Point2f position = tip.position, axis = tip.direction;
  for (int round = 0; round < 3; ++round) {
    const cv::Point2f across(-axis.y, axis.x);
    // Least squares of the middle's lateral offset against depth: offset = a + slope * depth.
    float sd = 0, so = 0, sdd = 0, sdo = 0;
    for (int i = 0; i < kSections; ++i) {
      const float depth = (0.5f + 0.25f * i) * width;
      const cv::Point2f q = position - axis * depth;
      const float left = Extent(region, hand, q, -across, 3 * width, 0.5f);
      const float right = Extent(region, hand, q, across, 3 * width, 0.5f);
      if (!Inside(region, hand, q) || left + right > 2.0f * width) return tip.position;
      const float offset = 0.5f * (right - left);
      sd += depth, so += offset, sdd += depth * depth, sdo += depth * offset;
    }
    const float slope = (kSections * sdo - sd * so) / (kSections * sdd - sd * sd);
    axis = Normalized(axis - across * slope);
    const int half = std::max(3, static_cast<int>(2 * width));
    if (!ExtremeAlong(hand.contour, tip.contour_index, half, axis, position, 2 * width, &position))
      return tip.position;
  }
  return position;
}

bool FingertipDetector::Inside(const cv::Mat& region, const Hand& hand, cv::Point2f p) const {
  const int x = cvRound(p.x) + 1 - hand.bbox.x, y = cvRound(p.y) + 1 - hand.bbox.y;
  return x >= 0 && y >= 0 && x < region.cols && y < region.rows && region.at<uint8_t>(y, x);
}

float FingertipDetector::Extent(const cv::Mat& region, const Hand& hand, cv::Point2f from,
                                cv::Point2f direction, float limit, float step) const {
  // Distance from `from` to the region's edge along `direction` (a unit vector), in
  // steps of `step` px; a gap ends the march, so a separate finger across it does not count.
  float s = 0;
  while (s < limit && Inside(region, hand, from + direction * (s + step))) s += step;
  return s;
}

float FingertipDetector::MeasureWidth(const cv::Mat& region, const Hand& hand,
                                      const Fingertip& tip) const {
  // Width across the finger axis, one expected finger width below the tip.
  const float expected = static_cast<float>(params_.finger_width) * hand.palm_radius;
  const cv::Point2f centre = tip.position - tip.direction * expected;
  if (!Inside(region, hand, centre)) return 0;
  const cv::Point2f across(-tip.direction.y, tip.direction.x);
  const float limit = 3.0f * hand.palm_radius;
  return Extent(region, hand, centre, across, limit, 0.5f) +
         Extent(region, hand, centre, -across, limit, 0.5f);
}

void FingertipDetector::FindFusedNeighbours(const cv::Mat& region, const Hand& hand, int step) {
  // A finger pressed against a longer one has no peak of its own: it shows as a step
  // in the longer finger's side. Walk down each finger's axis and watch the side
  // extents; where one grows by most of a finger width, a neighbour's tip begins.
  const float expected = static_cast<float>(params_.finger_width) * hand.palm_radius;
  const float min_distance = static_cast<float>(params_.min_tip_distance) * hand.palm_radius;
  const float jump = static_cast<float>(params_.neighbour_jump) * expected;
  const float limit = 2.0f * hand.palm_radius;
  // A curled finger's knuckle makes a step too, but further down than a fused tip.
  const float max_depth = static_cast<float>(params_.neighbour_max_depth) * hand.palm_radius;
  // ... and lies nearer the palm than the tip of a fused (extended) finger does.
  const float neighbour_distance =
      static_cast<float>(params_.neighbour_min_distance) * hand.palm_radius;
  const std::vector<cv::Point>& c = hand.contour;
  const int n = static_cast<int>(c.size());
  const size_t count = tips_.size();
  const int rise = std::max(2, static_cast<int>(std::lround(0.6f * expected)));  // steps, 1 px each
  for (size_t t = 0; t < count; ++t) {
    const Fingertip tip = tips_[t];
    const cv::Point2f across(-tip.direction.y, tip.direction.x);
    for (float side : {-1.0f, 1.0f}) {
      const cv::Point2f out = across * side;
      // The side extent at each depth below the tip, down to where the axis leaves the hand.
      profile_.clear();
      for (float depth = 0.5f * expected; depth < max_depth + expected; depth += 1.0f) {
        const cv::Point2f axis = tip.position - tip.direction * depth;
        if (!Inside(region, hand, axis)) break;
        // 1 px steps resolve the jump (half a finger width) well enough.
        profile_.push_back(Extent(region, hand, axis, out, limit, 1.0f));
      }
      float plateau = profile_.empty() ? 0 : profile_[0];
      const int m = static_cast<int>(profile_.size());
      for (int k = rise; k + rise < m; ++k) {
        plateau = std::min(plateau, profile_[k - rise]);
        // A fingertip beside the finger: an abrupt step (within `rise` px of depth)
        // that stays (a finger follows it), not the gradual widening toward the palm.
        const bool step_up =
            profile_[k] - profile_[k - rise] >= jump && profile_[k] - plateau >= jump;
        const bool stays = profile_[k + rise] - plateau >= jump;
        if (!step_up || !stays) continue;
        const float depth = 0.5f * expected + static_cast<float>(k);
        if (depth > max_depth) break;
        const cv::Point2f axis = tip.position - tip.direction * depth;
        const cv::Point2f guess = axis + out * (plateau + 0.5f * expected);
        if (cv::norm(guess - hand.palm_center) < min_distance) break;
        int best = -1;
        float best_along = -1e30f;
        for (int j = 0; j < n; ++j) {
          const cv::Point2f d = cv::Point2f(c[j]) - guess;
          const float along = Dot(d, tip.direction);
          // Beyond the finger's own edge, within the neighbour's width.
          const float lateral = Dot(d, out);
          if (lateral < -0.25f * expected || lateral > 0.5f * expected ||
              std::abs(along) > expected)
            continue;
          if (along > best_along) best_along = along, best = j;
        }
        // A tip is a top inside the window; where two separate fingers merge (the
        // bottom of a V) the outline keeps rising to the window's edge instead.
        if (best < 0 || best_along > 0.7f * expected) continue;
        Fingertip neighbour = Refine(hand, best, std::max(3, step / 2));
        neighbour.direction = tip.direction;
        neighbour.width = expected;
        if (cv::norm(neighbour.position - hand.palm_center) < neighbour_distance) break;
        tips_.push_back(neighbour);
        plateau = profile_[k];  // a further step on this side is a further finger
        k += rise;
      }
    }
  }
}

void FingertipDetector::SplitTouching(const Hand& hand, int step) {
  const float expected = static_cast<float>(params_.finger_width) * hand.palm_radius;
  const std::vector<cv::Point>& c = hand.contour;
  const int n = static_cast<int>(c.size());
  std::vector<Fingertip>& out = scratch_;
  out.clear();
  for (const Fingertip& tip : tips_) {
    if (tip.width < params_.split_ratio * expected) {
      out.push_back(tip);
      continue;
    }
    // Fingers pressed together are narrower than apart: a group at least split_ratio
    // fingers wide holds two or more. Each is the extreme contour point along the axis
    // within its share of the group's width.
    const int fingers = std::clamp(static_cast<int>(std::lround(tip.width / expected)), 2, 4);
    const cv::Point2f across(-tip.direction.y, tip.direction.x);
    const float share = tip.width / fingers;
    for (int f = 0; f < fingers; ++f) {
      const float lateral = (f - (fingers - 1) * 0.5f) * share;
      float best = -1e30f;
      int best_index = -1;
      for (int k = -2 * step; k <= 2 * step; ++k) {
        const int j = (tip.contour_index + k + n) % n;
        const cv::Point2f d = cv::Point2f(c[j]) - tip.position;
        if (std::abs(Dot(d, across) - lateral) > share * 0.5f) continue;
        const float along = Dot(d, tip.direction);
        if (along > best) best = along, best_index = j;
      }
      if (best_index < 0) continue;
      Fingertip part = Refine(hand, best_index, std::max(3, step / 2));
      part.direction = tip.direction;
      part.width = share;
      out.push_back(part);
    }
  }
  tips_.swap(out);
}

bool FingertipDetector::StandsFree(const cv::Mat& region, const Hand& hand,
                                   const Fingertip& tip) const {
  // Walking down the finger's axis from half a finger width below the tip, every
  // cross-section stays inside the hand and at most one finger (split_ratio finger
  // widths) wide. A curled finger's bump is wider (two phalanges side by side) and
  // short: the section meets the palm or the next finger within a few pixels.
  const float expected = static_cast<float>(params_.finger_width) * hand.palm_radius;
  const float widest = static_cast<float>(params_.split_ratio) * expected;
  const float length = static_cast<float>(params_.min_free_length) * hand.palm_radius;
  const cv::Point2f across(-tip.direction.y, tip.direction.x);
  for (float depth = 0.5f * expected; depth <= length; depth += 1.0f) {
    const cv::Point2f axis = tip.position - tip.direction * depth;
    if (!Inside(region, hand, axis)) return false;
    const float left = Extent(region, hand, axis, -across, widest, 0.5f);
    if (left + Extent(region, hand, axis, across, widest - left, 0.5f) >= widest) return false;
  }
  return true;
}

void FingertipDetector::DropCurled(const cv::Mat& region, const Hand& hand) {
  // Beyond free_distance only a finger reaches; nearer, a tip must stand free.
  const float near = static_cast<float>(params_.free_distance) * hand.palm_radius;
  tips_.erase(std::remove_if(tips_.begin(), tips_.end(),
                             [&](const Fingertip& tip) {
                               return Length(tip.position - hand.palm_center) < near &&
                                      !StandsFree(region, hand, tip);
                             }),
              tips_.end());
}

void FingertipDetector::Merge(const Hand& hand) {
  // Candidates nearer than the merge radius are one fingertip: keep the farther one.
  const float radius = static_cast<float>(params_.merge_distance) * hand.palm_radius;
  std::sort(tips_.begin(), tips_.end(), [&](const Fingertip& a, const Fingertip& b) {
    return Length(a.position - hand.palm_center) > Length(b.position - hand.palm_center);
  });
  std::vector<Fingertip>& kept = scratch_;
  kept.clear();
  for (const Fingertip& tip : tips_) {
    bool near = false;
    for (const Fingertip& k : kept) near = near || Length(k.position - tip.position) < radius;
    if (!near && static_cast<int>(kept.size()) < kMaxFingertips) kept.push_back(tip);
  }
  tips_.swap(kept);
}

}  // namespace handar
