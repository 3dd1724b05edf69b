#include "gesture/hand_template.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/imgproc.hpp>

namespace handar {

HandNormalizer::HandNormalizer(const HandTemplateParams& params) : params_(params) {
  ValidateParams(params_, "template");
  if (params_.blur_sigma > 0) {
    // The size cv::GaussianBlur picks for a float image and this sigma.
    const int taps = cvRound(params_.blur_sigma * 4 * 2 + 1) | 1;
    blur_kernel_ = cv::getGaussianKernel(taps, params_.blur_sigma, CV_32F);
  }
}

namespace {

// Sets to `value` the pixels of `image` (CV_32F) whose centres lie within `radius` of
// `centre` (all in pixels): a filled disc without cv::circle's per-call polygon.
void FillDisc(const cv::Point2d& centre, double radius, float value, cv::Mat* image) {
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y - radius)));
  const int y1 = std::min(image->rows - 1, static_cast<int>(std::ceil(centre.y + radius)));
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x - radius)));
  const int x1 = std::min(image->cols - 1, static_cast<int>(std::ceil(centre.x + radius)));
  for (int y = y0; y <= y1; ++y) {
    float* row = image->ptr<float>(y);
    for (int x = x0; x <= x1; ++x) {
      const double dx = x - centre.x, dy = y - centre.y;
      if (dx * dx + dy * dy <= radius * radius) row[x] = value;
    }
  }
}

// Index `i` reflected into 0..n-1 as BORDER_REFLECT_101 does (n > 1).
int Reflect101(int i, int n) {
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}

// Sets to zero every pixel of a continuous image (Mat::setTo allocates for its scalar).
void Clear(cv::Mat* image) {
  CV_Assert(image->isContinuous());
  std::memset(image->data, 0, image->total() * image->elemSize());
}

}  // namespace

void FillPolygon(const std::vector<cv::Point>& outline, int shift, cv::Mat* mask,
                 std::vector<cv::Point2d>* crossings) {
  CV_Assert(mask->type() == CV_8UC1);
  const int n = static_cast<int>(outline.size());
  if (n == 0) return;
  const double unit = 1.0 / (1 << shift);
  // As cv::fillPoly: a vertex's row is rounded to a whole pixel, its column stays sub-pixel.
  const auto x_of = [&](int i) { return outline[i].x * unit; };
  const auto y_of = [&](int i) { return static_cast<int>(std::floor(outline[i].y * unit + 0.5)); };
  // Where each edge crosses the rows it spans, half-open at its lower end (a vertex on a
  // row counts once); then, row by row, the pixels between each pair of crossings.
  crossings->clear();
  for (int i = 0; i < n; ++i) {
    const int j = i + 1 < n ? i + 1 : 0;
    const int ya = y_of(i), yb = y_of(j);
    if (ya == yb) continue;
    const int first = std::max(0, std::min(ya, yb));
    const int last = std::min(mask->rows - 1, std::max(ya, yb) - 1);
    const double slope = (x_of(j) - x_of(i)) / (yb - ya);
    for (int y = first; y <= last; ++y) crossings->emplace_back(x_of(i) + (y - ya) * slope, y);
  }
  std::sort(crossings->begin(), crossings->end(), [](const cv::Point2d& a, const cv::Point2d& b) {
    return a.y < b.y || (a.y == b.y && a.x < b.x);
  });
  // A row's crossings come in pairs (rows are never cut short); a pair never spans rows.
  for (size_t k = 0; k + 1 < crossings->size();) {
    const cv::Point2d& from = (*crossings)[k];
    const cv::Point2d& to = (*crossings)[k + 1];
    if (from.y != to.y) {
      ++k;
      continue;
    }
    const int x0 = std::max(0, static_cast<int>(std::ceil(from.x)));
    const int x1 = std::min(mask->cols - 1, static_cast<int>(std::floor(to.x)));
    if (x0 <= x1) std::memset(mask->ptr<uint8_t>(static_cast<int>(from.y)) + x0, 255, x1 - x0 + 1);
    k += 2;
  }
  // The outline itself, as 8-connected lines (each edge's end is the next one's start).
  const auto round = [](double v) { return static_cast<int>(std::floor(v + 0.5)); };
  for (int i = 0; i < n; ++i) {
    const int j = i + 1 < n ? i + 1 : 0;
    const double dx = x_of(j) - x_of(i), dy = y_of(j) - y_of(i);
    const int steps =
        std::max(1, static_cast<int>(std::ceil(std::max(std::abs(dx), std::abs(dy)))));
    const double step_x = dx / steps, step_y = dy / steps;
    for (int k = 0; k < steps; ++k) {
      const int x = round(x_of(i) + step_x * k), y = round(y_of(i) + step_y * k);
      if (x >= 0 && y >= 0 && x < mask->cols && y < mask->rows) mask->ptr<uint8_t>(y)[x] = 255;
    }
  }
}

double ConvexHullArea(const std::vector<cv::Point>& points, std::vector<cv::Point>* sorted,
                      std::vector<cv::Point>* hull) {
  sorted->assign(points.begin(), points.end());
  std::sort(sorted->begin(), sorted->end(), [](const cv::Point& a, const cv::Point& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  sorted->erase(std::unique(sorted->begin(), sorted->end()), sorted->end());
  const int n = static_cast<int>(sorted->size());
  if (n < 3) return 0;
  const auto cross = [](const cv::Point& o, const cv::Point& a, const cv::Point& b) {
    return static_cast<int64_t>(a.x - o.x) * (b.y - o.y) -
           static_cast<int64_t>(a.y - o.y) * (b.x - o.x);
  };
  // Lower hull left to right, then upper hull right to left, each turning one way only.
  hull->resize(2 * n);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross((*hull)[k - 2], (*hull)[k - 1], (*sorted)[i]) <= 0) --k;
    (*hull)[k++] = (*sorted)[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross((*hull)[k - 2], (*hull)[k - 1], (*sorted)[i]) <= 0) --k;
    (*hull)[k++] = (*sorted)[i];
  }
  int64_t twice_area = 0;  // the last point repeats the first
  for (int i = 0; i + 1 < k; ++i)
    twice_area += static_cast<int64_t>((*hull)[i].x) * (*hull)[i + 1].y -
                  static_cast<int64_t>((*hull)[i + 1].x) * (*hull)[i].y;
  return std::abs(twice_area) / 2.0;
}

void SeparableBlur(const cv::Mat& kernel, cv::Mat* image, cv::Mat* rows_buffer) {
  CV_Assert(image->type() == CV_32F && kernel.type() == CV_32F && image->isContinuous());
  const int taps = static_cast<int>(kernel.total()), half = taps / 2;
  const float* k = kernel.ptr<float>();
  const int rows = image->rows, cols = image->cols;
  if (rows < 2 || cols < 2) return;
  rows_buffer->create(rows, cols, CV_32F);
  for (int y = 0; y < rows; ++y) {  // along x into the buffer
    const float* in = image->ptr<float>(y);
    float* out = rows_buffer->ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      float sum = 0;
      for (int t = 0; t < taps; ++t) sum += k[t] * in[Reflect101(x + t - half, cols)];
      out[x] = sum;
    }
  }
  for (int y = 0; y < rows; ++y) {  // along y back into the image
    float* out = image->ptr<float>(y);
    for (int x = 0; x < cols; ++x) out[x] = 0;
    for (int t = 0; t < taps; ++t) {
      const float* in = rows_buffer->ptr<float>(Reflect101(y + t - half, rows));
      for (int x = 0; x < cols; ++x) out[x] += k[t] * in[x];
    }
  }
}

void HandNormalizer::Process(const Hand& hand, const cv::Mat& bgr, cv::Mat* normalized) {
  const int size = params_.size;
  const double r = std::max(1.0f, hand.palm_radius);
  // Turn so the wrist points down the image (+y), scale the window to `size`.
  const cv::Point2d wrist =
      params_.align_rotation ? cv::Point2d(hand.wrist_direction) : cv::Point2d(0, 1);
  const double angle = std::atan2(wrist.x, wrist.y);
  const double scale = size / (params_.window_radii * r);
  const cv::Point2d up = -wrist;
  const cv::Point2d centre = cv::Point2d(hand.palm_center) + up * (params_.window_shift * r);
  // x' = scale * R(angle) * (x - centre) + size/2: R turns the wrist direction onto +y.
  const double c = std::cos(angle) * scale, s = std::sin(angle) * scale;
  const cv::Matx23d to_window(c, -s, size / 2.0 - (c * centre.x - s * centre.y),  //
                              s, c, size / 2.0 - (s * centre.x + c * centre.y));
  std::vector<cv::Point>& outline = outline_;
  outline.resize(hand.contour.size());
  for (size_t i = 0; i < outline.size(); ++i) {
    const cv::Point2d p = hand.contour[i];
    // 4 fractional bits: the outline keeps its sub-pixel shape.
    outline[i] =
        cv::Point(cvRound(16 * (to_window(0, 0) * p.x + to_window(0, 1) * p.y + to_window(0, 2))),
                  cvRound(16 * (to_window(1, 0) * p.x + to_window(1, 1) * p.y + to_window(1, 2))));
  }
  mask_.create(size, size, CV_8UC1);
  Clear(&mask_);
  FillPolygon(outline, 4, &mask_, &crossings_);
  mask_.convertTo(*normalized, CV_32F, 1.0 / 255);
  if (params_.grey_levels) {
    // Luminance in the same window, stretched to 0..1 over the hand, inside the mask.
    cv::cvtColor(bgr, grey_, cv::COLOR_BGR2GRAY);
    cv::warpAffine(grey_, warped_, cv::Mat(to_window), cv::Size(size, size), cv::INTER_AREA);
    warped_.convertTo(warped_, CV_32F, 1.0 / 255);
    double low = 0, high = 1;
    cv::minMaxLoc(warped_, &low, &high, nullptr, nullptr, mask_);
    warped_ = (warped_ - low) * (1.0 / std::max(1e-3, high - low));
    cv::multiply(*normalized, warped_, *normalized);
  }
  if (params_.tip_weight > 0) {
    // The fingers tell the gestures apart, the palm mostly does not: a disc at every
    // extended fingertip weighs them up.
    tips_.create(size, size, CV_32F);
    Clear(&tips_);
    const double radius = params_.tip_radius * r * scale;
    for (const Fingertip& tip : hand.gesture_fingertips) {
      const cv::Point2d p = tip.position;
      const cv::Point2d mark(to_window(0, 0) * p.x + to_window(0, 1) * p.y + to_window(0, 2),
                             to_window(1, 0) * p.x + to_window(1, 1) * p.y + to_window(1, 2));
      FillDisc(mark, radius, 1.0f, &tips_);
    }
    cv::scaleAdd(tips_, params_.tip_weight, *normalized, *normalized);
    normalized->convertTo(*normalized, CV_32F, 1.0 / (1.0 + params_.tip_weight));
  }
  if (params_.blur_sigma > 0) SeparableBlur(blur_kernel_, normalized, &blur_rows_);
}

double HandNormalizer::Solidity(const Hand& hand) {
  if (hand.contour.size() < 3) return -1;
  const double hull_area = ConvexHullArea(hand.contour, &sorted_, &hull_);
  return hull_area > 0 ? std::min(1.0, cv::contourArea(hand.contour) / hull_area) : -1;
}

bool PearsonForm(const cv::Mat& image, cv::Mat* form) {
  CV_Assert(image.type() == CV_32F);
  image.reshape(1, 1).copyTo(*form);
  const float mean = static_cast<float>(cv::mean(*form)[0]);
  float* x = form->ptr<float>();  // (cv::subtract allocates for its scalar)
  for (size_t i = 0; i < form->total(); ++i) x[i] -= mean;
  const double norm = cv::norm(*form);
  if (norm < 1e-9) return false;
  form->convertTo(*form, CV_32F, 1.0 / norm);
  return true;
}

}  // namespace handar
