#include "vision/hand_extractor.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "core/image_buffer.h"

namespace handar {
namespace {

// A hand wholly inside the frame: its arm is found where the contour leaves a circle of
// kArmCircle palm radii around the palm centre, in a branch at least kArmWidth wide that
// reaches kArmReach (further than any finger) or is the only branch.
constexpr float kArmCircle = 2.0f, kArmWidth = 0.7f, kArmReach = 3.5f;

cv::Point2f Normalized(cv::Point2f v) {
  const float n = std::hypot(v.x, v.y);
  return n > 1e-6f ? v / n : cv::Point2f(0, 1);
}

// Calls run(first, end) for every maximal run of indices i (taken modulo n) on which
// inside(i) holds, walking once round from an index where it does not, so that no run
// wraps past the start. Returns false, reporting nothing, when no such index exists.
template <class Inside, class Run>
bool ForEachRun(int n, const Inside& inside, const Run& run) {
  int start = 0;
  while (start < n && inside(start)) ++start;
  if (start == n) return false;
  for (int i = start; i < start + n;) {
    if (!inside(i)) {
      ++i;
      continue;
    }
    const int first = i;
    while (i < start + n && inside(i)) ++i;
    run(first, i);
  }
  return true;
}

}  // namespace

HandExtractor::HandExtractor(const HandExtractorParams& params) : params_(params) {
  ValidateParams(params_, "hands");
  buffers_.resize(2);
  spare_.resize(2);
  for (Hand& hand : spare_) {
    hand.fingertips.reserve(kMaxFingertips);
    hand.gesture_fingertips.reserve(kMaxFingertips);
  }
  by_area_.reserve(64);
}

void HandExtractor::Process(const cv::Mat& mask, std::vector<Hand>* hands) {
  CV_Assert(mask.type() == CV_8UC1);
  // The previous hands' buffers go back to the spares before those hands are dropped.
  for (size_t k = 0; k < hands->size() && k < spare_.size(); ++k) {
    (*hands)[k].contour.swap(spare_[k].contour);
    (*hands)[k].fingertips.swap(spare_[k].fingertips);
    (*hands)[k].gesture_fingertips.swap(spare_[k].gesture_fingertips);
  }
  hands->clear();
  contours_.Trace(mask);

  const double min_area = params_.min_area_fraction * mask.total();
  std::vector<std::pair<double, int>>& by_area = by_area_;
  by_area.clear();
  for (int i = 0; i < contours_.count(); ++i) {
    const std::vector<cv::Point>& contour = contours_.contour(i);
    if (contour.size() < 8) continue;
    const double area = cv::contourArea(contour);
    if (area >= min_area && area > 0) by_area.emplace_back(area, i);
  }
  std::sort(by_area.begin(), by_area.end(), std::greater<>());
  const int count = std::min<int>(params_.max_hands, by_area.size());
  hands->resize(count);
  for (int k = 0; k < count; ++k) {
    Hand& hand = (*hands)[k];
    hand.contour.swap(spare_[k].contour);
    hand.fingertips.swap(spare_[k].fingertips);
    hand.gesture_fingertips.swap(spare_[k].gesture_fingertips);
    hand.fingertips.clear();
    hand.gesture_fingertips.clear();
    const std::vector<cv::Point>& contour = contours_.contour(by_area[k].second);
    hand.contour.assign(contour.begin(), contour.end());
    // findContours gives outer contours clockwise on screen (y down); keep one order.
    if (cv::contourArea(hand.contour, true) < 0)
      std::reverse(hand.contour.begin(), hand.contour.end());
    hand.area = by_area[k].first;
    hand.bbox = cv::boundingRect(hand.contour);
    FindPalm(k, &hand);
    FindWrist(mask.size(), &hand);
  }
}

void HandExtractor::FillRegion(const std::vector<cv::Point>& contour, const cv::Rect& box,
                               Buffers* b) {
  // Everything the contour encloses, holes included: the pixels that the background
  // outside cannot reach (4-connected, from the 1 px margin) without crossing the
  // contour, which is 8-connected. The same pixels as cv::fillPoly of the contour
  // (tests/vision/hand_extractor_test.cc), without its per-call edge tables.
  constexpr uint8_t kOutside = 1, kInside = 255;
  cv::Mat& region = b->region;
  region = GrowView(&b->region_storage, box.height + 2, box.width + 2, CV_8UC1);
  SetZero(&region);
  for (const cv::Point& p : contour) region.at<uint8_t>(p.y + 1 - box.y, p.x + 1 - box.x) = kInside;
  const int cols = region.cols, rows = region.rows;
  const size_t step = region.step1();
  uint8_t* data = region.data;
  flood_.clear();
  flood_.push_back(0);
  data[0] = kOutside;
  while (!flood_.empty()) {
    const int at = flood_.back();
    flood_.pop_back();
    const int y = at / cols, x = at - y * cols;
    uint8_t* p = data + y * step + x;
    auto visit = [&](uint8_t* q, int next) {
      if (*q == 0) *q = kOutside, flood_.push_back(next);
    };
    if (x > 0) visit(p - 1, at - 1);
    if (x + 1 < cols) visit(p + 1, at + 1);
    if (y > 0) visit(p - step, at - cols);
    if (y + 1 < rows) visit(p + step, at + cols);
  }
  for (int y = 0; y < rows; ++y) {
    uint8_t* row = region.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) row[x] = row[x] == kOutside ? 0 : kInside;
  }
}

void HandExtractor::FindPalm(int index, Hand* hand) {
  // The region is filled from the contour: holes (an O gesture, a ring) do not move
  // the palm centre. One pixel of margin so the distance to the background is defined.
  const cv::Rect box = hand->bbox;
  Buffers& b = buffers_[index];
  FillRegion(hand->contour, box, &b);
  // The palm is a wide, smooth blob: its distance transform can be taken on a region
  // shrunk to at most distance_max_side pixels with no visible loss, at a fraction of
  // the cost.
  const int longest = std::max(b.region.cols, b.region.rows);
  const int shrink =
      std::max(1, (longest + params_.distance_max_side - 1) / params_.distance_max_side);
  b.shrink = shrink;
  const cv::Mat* source = &b.region;
  if (shrink > 1) {
    // Each cell of shrink x shrink pixels of the inside (without the margin) is region
    // where at least half of it is, as cv::resize(INTER_AREA) then threshold at 127 of
    // the inside padded with background to whole cells; then a fresh zero margin: the
    // image border must stay background, or an arm leaving through a corner pulls the
    // maximum onto it.
    const int small_cols = (box.width + shrink - 1) / shrink;
    const int small_rows = (box.height + shrink - 1) / shrink;
    b.small_region = GrowView(&b.small_storage, small_rows + 2, small_cols + 2, CV_8UC1);
    SetZero(&b.small_region);
    const int half = shrink * shrink;  // compared with twice the count
    for (int cy = 0; cy < small_rows; ++cy) {
      uint8_t* out = b.small_region.ptr<uint8_t>(cy + 1) + 1;
      const int y_end = std::min(box.height, (cy + 1) * shrink);
      for (int cx = 0; cx < small_cols; ++cx) {
        const int x_begin = cx * shrink, x_end = std::min(box.width, x_begin + shrink);
        int inside = 0;
        for (int y = cy * shrink; y < y_end; ++y) {
          const uint8_t* row = b.region.ptr<uint8_t>(y + 1) + 1;
          for (int x = x_begin; x < x_end; ++x) inside += row[x] != 0;
        }
        out[cx] = 2 * inside >= half ? 255 : 0;
      }
    }
    source = &b.small_region;
  }
  b.distance = GrowView(&b.distance_storage, source->rows, source->cols, CV_32FC1);
  chamfer_.Compute(*source, &b.distance);
  const cv::Mat& distance = b.distance;
  double max_value = 0;
  cv::Point max_at;
  cv::minMaxLoc(distance, nullptr, &max_value, nullptr, &max_at);
  // Sub-pixel centre: centroid of the plateau near the maximum (the maximum alone
  // jumps between pixels of a flat ridge from frame to frame).
  const float plateau = static_cast<float>(max_value) - 0.75f;
  const int r = static_cast<int>(std::ceil(max_value * 0.5));
  double sx = 0, sy = 0, sw = 0;
  for (int y = std::max(0, max_at.y - r); y <= std::min(distance.rows - 1, max_at.y + r); ++y) {
    const float* d = distance.ptr<float>(y);
    for (int x = std::max(0, max_at.x - r); x <= std::min(distance.cols - 1, max_at.x + r); ++x)
      if (d[x] >= plateau) {
        const double w = d[x] - plateau;
        sx += w * x;
        sy += w * y;
        sw += w;
      }
  }
  // Both grids have a 1 px margin; inside it, pixel centres map as (x + 0.5) * f - 0.5
  // (whole cells: the inside is padded to them).
  const cv::Point2f at =
      (sw > 0 ? cv::Point2f(sx / sw, sy / sw) : cv::Point2f(max_at)) - cv::Point2f(1, 1);
  const float f = static_cast<float>(shrink);
  const cv::Point2f local = (at + cv::Point2f(0.5f, 0.5f)) * f - cv::Point2f(0.5f, 0.5f);
  hand->palm_center = local + cv::Point2f(box.x, box.y);
  hand->palm_radius = static_cast<float>(max_value) * f;
}

void HandExtractor::CoreMask(int index, double fraction, float palm_radius, cv::Mat* core) {
  Buffers& b = buffers_[index];
  const int shrink = b.shrink;
  const float limit = static_cast<float>(fraction) * palm_radius / shrink;
  *core = GrowView(&b.core_storage, b.region.rows, b.region.cols, CV_8UC1);
  if (shrink == 1) {
    for (int y = 0; y < core->rows; ++y) {
      const float* d = b.distance.ptr<float>(y);
      uint8_t* out = core->ptr<uint8_t>(y);
      for (int x = 0; x < core->cols; ++x) out[x] = d[x] > limit ? 255 : 0;
    }
    return;
  }
  // Each region pixel takes the value of the cell it lies in; the margin stays zero.
  SetZero(core);
  for (int y = 1; y + 1 < core->rows; ++y) {
    const float* d = b.distance.ptr<float>((y - 1) / shrink + 1);
    uint8_t* out = core->ptr<uint8_t>(y);
    for (int x = 1; x + 1 < core->cols; ++x) out[x] = d[(x - 1) / shrink + 1] > limit ? 255 : 0;
  }
}

void HandExtractor::FindWrist(const cv::Size& frame, Hand* hand) const {
  // Where the arm leaves the image: the mean of the contour points on the border. The
  // contour meets the border in runs, the arm's and one for each finger the frame cuts
  // off; a run narrower than kArmWidth palm radii is a finger (about 0.4 wide) and is
  // left out when a wider one exists.
  const std::vector<cv::Point>& c = hand->contour;
  const int n = static_cast<int>(c.size());
  const float m = static_cast<float>(params_.border_margin);
  auto on_border = [&](int i) {
    const cv::Point& p = c[i % n];
    return p.x < m || p.y < m || p.x >= frame.width - m || p.y >= frame.height - m;
  };
  cv::Point2f wide_sum(0, 0), narrow_sum(0, 0);
  int wide_count = 0, narrow_count = 0;
  const bool off_border = ForEachRun(n, on_border, [&](int first, int end) {
    cv::Point2f sum(0, 0);
    for (int i = first; i < end; ++i) sum += cv::Point2f(c[i % n]);
    const bool wide =
        cv::norm(cv::Point2f(c[first % n] - c[(end - 1) % n])) >= kArmWidth * hand->palm_radius;
    (wide ? wide_sum : narrow_sum) += sum;
    (wide ? wide_count : narrow_count) += end - first;
  });
  if (!off_border && n > 0) {  // the whole contour on the border
    for (const cv::Point& p : c) wide_sum += cv::Point2f(p);
    wide_count = n;
  }
  if (wide_count + narrow_count > 0) {
    const cv::Point2f mean = wide_count > 0 ? wide_sum / wide_count : narrow_sum / narrow_count;
    hand->wrist_direction = Normalized(mean - hand->palm_center);
    return;
  }
  // A hand wholly inside the frame (a sleeve ends the arm in view). Where the contour
  // leaves a circle of kArmCircle palm radii it does so in branches: each finger under
  // about 0.4 palm radii wide, the forearm over kArmWidth. The arm is the branch that
  // wide reaching furthest from the palm, when it reaches further than a finger does or
  // nothing else leaves the circle (a fist): fingers held together are that wide too,
  // and end within about three palm radii.
  const float circle = kArmCircle * hand->palm_radius;
  auto beyond = [&](int i) {
    const cv::Point2f d = cv::Point2f(c[i % n]) - hand->palm_center;
    return d.x * d.x + d.y * d.y > circle * circle;
  };
  float best_reach = 0;
  int branches = 0;
  cv::Point2f arm(0, 0);
  ForEachRun(n, beyond, [&](int first, int end) {
    ++branches;
    float reach = 0;
    for (int i = first; i < end; ++i)
      reach =
          std::max(reach, static_cast<float>(cv::norm(cv::Point2f(c[i % n]) - hand->palm_center)));
    const cv::Point2f a(c[first % n]), b(c[(end - 1) % n]);
    if (cv::norm(a - b) >= kArmWidth * hand->palm_radius && reach > best_reach) {
      best_reach = reach;
      arm = 0.5f * (a + b) - hand->palm_center;
    }
  });
  if (best_reach > 0 && (best_reach >= kArmReach * hand->palm_radius || branches == 1)) {
    hand->wrist_direction = Normalized(arm);
    return;
  }
  // Otherwise (the arm ends near the wrist): the wrist lies opposite the mass of the far
  // contour (fingers reach further from the palm than the wrist does).
  cv::Point2f far_sum(0, 0);
  const float reach = 1.5f * hand->palm_radius;
  for (const cv::Point& p : c) {
    const cv::Point2f d = cv::Point2f(p) - hand->palm_center;
    if (std::hypot(d.x, d.y) > reach) far_sum += d;
  }
  hand->wrist_direction = Normalized(-far_sum);
}

}  // namespace handar
