#include "vision/hand_extractor.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

namespace handar {
namespace {

cv::Point2f Normalized(cv::Point2f v) {
  const float n = std::hypot(v.x, v.y);
  return n > 1e-6f ? v / n : cv::Point2f(0, 1);
}

}  // namespace

HandExtractor::HandExtractor(const HandExtractorParams& params) : params_(params) {
  ValidateParams(params_, "hands");
  regions_.resize(2);
  distances_.resize(2);
  distance_shrink_.assign(2, 1);
}

void HandExtractor::Process(const cv::Mat& mask, std::vector<Hand>* hands) {
  CV_Assert(mask.type() == CV_8UC1);
  hands->clear();
  contours_.clear();
  cv::findContours(mask, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);

  const double min_area = params_.min_area_fraction * mask.total();
  std::vector<std::pair<double, int>>& by_area = by_area_;
  by_area.clear();
  for (int i = 0; i < static_cast<int>(contours_.size()); ++i) {
    if (contours_[i].size() < 8) continue;
    const double area = cv::contourArea(contours_[i]);
    if (area >= min_area && area > 0) by_area.emplace_back(area, i);
  }
  std::sort(by_area.begin(), by_area.end(), std::greater<>());
  const int count = std::min<int>(params_.max_hands, by_area.size());
  hands->resize(count);
  for (int k = 0; k < count; ++k) {
    Hand& hand = (*hands)[k];
    hand.contour = std::move(contours_[by_area[k].second]);
    // findContours gives outer contours clockwise on screen (y down); keep one order.
    if (cv::contourArea(hand.contour, true) < 0)
      std::reverse(hand.contour.begin(), hand.contour.end());
    hand.area = by_area[k].first;
    hand.bbox = cv::boundingRect(hand.contour);
    FindPalm(k, &hand);
    FindWrist(mask.size(), &hand);
  }
}

void HandExtractor::FindPalm(int index, Hand* hand) {
  // The region is filled from the contour: holes (an O gesture, a ring) do not move
  // the palm centre. One pixel of margin so the distance to the background is defined.
  const cv::Rect box = hand->bbox;
  cv::Mat& region = regions_[index];
  region.create(box.height + 2, box.width + 2, CV_8UC1);
  region.setTo(0);
  const cv::Point* points = hand->contour.data();
  const int count = static_cast<int>(hand->contour.size());
  cv::fillPoly(region, &points, &count, 1, 255, cv::LINE_8, 0, cv::Point(1 - box.x, 1 - box.y));
  // The palm is a wide, smooth blob: its distance transform can be taken on a region
  // shrunk to at most distance_max_side pixels with no visible loss, at a fraction of
  // the cost.
  const int longest = std::max(region.cols, region.rows);
  const int shrink =
      std::max(1, (longest + params_.distance_max_side - 1) / params_.distance_max_side);
  distance_shrink_[index] = shrink;
  const cv::Mat* source = &region;
  if (shrink > 1) {
    // Shrink the inside (without the margin) and give it a fresh zero margin: the
    // image border must stay background, or an arm leaving through a corner pulls the
    // maximum onto it.
    const cv::Mat inside = region(cv::Rect(1, 1, box.width, box.height));
    const cv::Size small((box.width + shrink - 1) / shrink, (box.height + shrink - 1) / shrink);
    cv::resize(inside, shrunk_, small, 0, 0, cv::INTER_AREA);
    cv::threshold(shrunk_, shrunk_, 127, 255, cv::THRESH_BINARY);
    cv::copyMakeBorder(shrunk_, small_region_, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    source = &small_region_;
  }
  cv::Mat& distance = distances_[index];
  cv::distanceTransform(*source, distance, cv::DIST_L2, cv::DIST_MASK_5, CV_32F);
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
  // (only approximately at the last, partial cell).
  const cv::Point2f at =
      (sw > 0 ? cv::Point2f(sx / sw, sy / sw) : cv::Point2f(max_at)) - cv::Point2f(1, 1);
  const float f = static_cast<float>(shrink);
  const cv::Point2f local = (at + cv::Point2f(0.5f, 0.5f)) * f - cv::Point2f(0.5f, 0.5f);
  hand->palm_center = local + cv::Point2f(box.x, box.y);
  hand->palm_radius = static_cast<float>(max_value) * f;
}

void HandExtractor::CoreMask(int index, double fraction, float palm_radius, cv::Mat* core) const {
  const int shrink = distance_shrink_[index];
  const float limit = static_cast<float>(fraction) * palm_radius / shrink;
  cv::compare(distances_[index], limit, *core, cv::CMP_GT);
  if (shrink > 1) {
    // Back to region coordinates: drop the small margin, scale up, add the margin.
    const cv::Mat& region = regions_[index];
    const cv::Mat inside = (*core)(cv::Rect(1, 1, core->cols - 2, core->rows - 2)).clone();
    cv::resize(inside, *core, cv::Size(inside.cols * shrink, inside.rows * shrink), 0, 0,
               cv::INTER_NEAREST);
    *core = (*core)(cv::Rect(0, 0, region.cols - 2, region.rows - 2)).clone();
    cv::copyMakeBorder(*core, *core, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  }
}

void HandExtractor::FindWrist(const cv::Size& frame, Hand* hand) const {
  // Where the arm leaves the image: the mean of the contour points on the border.
  const float m = static_cast<float>(params_.border_margin);
  cv::Point2f border_sum(0, 0);
  int border_count = 0;
  for (const cv::Point& p : hand->contour)
    if (p.x < m || p.y < m || p.x >= frame.width - m || p.y >= frame.height - m) {
      border_sum += cv::Point2f(p);
      ++border_count;
    }
  if (border_count > 0) {
    hand->wrist_direction = Normalized(border_sum / border_count - hand->palm_center);
    return;
  }
  // A hand wholly inside the frame: the wrist lies opposite the mass of the far contour
  // (fingers reach further from the palm than the wrist does).
  cv::Point2f far_sum(0, 0);
  const float reach = 1.5f * hand->palm_radius;
  for (const cv::Point& p : hand->contour) {
    const cv::Point2f d = cv::Point2f(p) - hand->palm_center;
    if (std::hypot(d.x, d.y) > reach) far_sum += d;
  }
  hand->wrist_direction = Normalized(-far_sum);
}

}  // namespace handar
