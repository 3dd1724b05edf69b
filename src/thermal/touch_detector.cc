#include "thermal/touch_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/image_buffer.h"
#include "vision/square_morphology.h"

namespace handar {
namespace {

constexpr int kHistogramBin = 10;  // centikelvin per bin of the surface-temperature histogram
constexpr float kNever = -1e9f;

}  // namespace

void TouchDetectorParams::CheckConsistency(const std::string& section) const {
  if (min_area_cm2 >= max_area_cm2)
    throw InputError("config: " + section + ".min_area_cm2 must be below max_area_cm2");
  if (report_contrast_c < min_contrast_c)
    throw InputError("config: " + section + ".report_contrast_c must be at least min_contrast_c");
}

TouchDetector::TouchDetector(const TouchDetectorParams& params, double mm_per_px)
    : params_(params), mm_per_px_(mm_per_px), histogram_(4 * (65536 / kHistogramBin + 1)) {
  ValidateParams(params_, "touch");
  if (!(mm_per_px > 0)) throw InputError("the surface scale (mm per px) must be positive");
  prints_.reserve(kMaxPrints);
  observations_.reserve(256);
  components_.reserve(1024);
}

void TouchDetector::Process(const cv::Mat& frame, double t, int64_t index,
                            std::vector<TouchEvent>* events) {
  const cv::Matx23d scale(mm_per_px_, 0, 0, 0, mm_per_px_, 0);
  Process(frame, t, index, scale, events);
}

void TouchDetector::Prepare(const cv::Mat& frame) {
  if (contrast_.size() == frame.size()) return;
  contrast_raw_.create(frame.size(), CV_32F);
  contrast_.create(frame.size(), CV_32F);
  hand_.create(frame.size(), CV_8U);
  near_hand_.create(frame.size(), CV_8U);
  hand_time_.create(frame.size(), CV_32F);
  hand_time_.setTo(kNever);
  hand_contrast_.create(frame.size(), CV_32F);
  SetZero(&hand_contrast_);
  prints_.clear();
}

// The surface is most of the view: its temperature is the median of the frame. The
// histogram covers only the bins between the frame's extremes, counted into four
// interleaved copies so that neighbouring pixels (usually in the same bin) do not wait on
// each other's increments.
float TouchDetector::SurfaceTemperature(const cv::Mat& frame) {
  if (frame.empty()) return 0;
  double lowest = 0, highest = 0;
  cv::minMaxLoc(frame, &lowest, &highest);
  const int first_bin = static_cast<int>(lowest) / kHistogramBin;
  const int bins = static_cast<int>(highest) / kHistogramBin - first_bin + 1;
  std::fill(histogram_.begin(), histogram_.begin() + 4 * bins, 0);
  int* h0 = histogram_.data() - first_bin;
  int* h1 = h0 + bins;
  int* h2 = h1 + bins;
  int* h3 = h2 + bins;
  for (int y = 0; y < frame.rows; ++y) {
    const uint16_t* row = frame.ptr<uint16_t>(y);
    int x = 0;
    for (; x + 4 <= frame.cols; x += 4) {
      ++h0[row[x] / kHistogramBin];
      ++h1[row[x + 1] / kHistogramBin];
      ++h2[row[x + 2] / kHistogramBin];
      ++h3[row[x + 3] / kHistogramBin];
    }
    for (; x < frame.cols; ++x) ++h0[row[x] / kHistogramBin];
  }
  const int half = static_cast<int>(frame.total() / 2);
  int sum = 0;
  for (int bin = first_bin; bin < first_bin + bins; ++bin) {
    sum += h0[bin] + h1[bin] + h2[bin] + h3[bin];
    if (sum > half) return static_cast<float>((bin + 0.5) * kHistogramBin);
  }
  return 0;
}

// Regions too large to be a print are the hand (or arm); they stamp the time and their
// contrast into each pixel they cover. Only the box around them (and the clearance
// around that) is touched; elsewhere nothing is near the hand.
void TouchDetector::MarkHand(double t) {
  const double px_area_cm2 = mm_per_px_ * mm_per_px_ / 100;
  const int largest_print = static_cast<int>(std::ceil(2 * params_.max_area_cm2 / px_area_cm2));
  const cv::Mat& labels = labeller_.labels();
  SetZero(&hand_);
  SetZero(&near_hand_);
  cv::Rect hand_box;
  for (const ContrastComponent& c : components_) {
    if (c.area <= largest_print) continue;
    hand_box |= c.bbox;
    for (int y = c.bbox.y; y < c.bbox.y + c.bbox.height; ++y) {
      const int* l = labels.ptr<int>(y);
      uint8_t* h = hand_.ptr<uint8_t>(y);
      for (int x = c.bbox.x; x < c.bbox.x + c.bbox.width; ++x) h[x] = h[x] | (l[x] == c.label);
    }
  }
  if (hand_box.empty()) return;
  const int r = params_.hand_clearance_px;
  const cv::Rect near_box =
      cv::Rect(hand_box.x - r, hand_box.y - r, hand_box.width + 2 * r, hand_box.height + 2 * r) &
      cv::Rect(0, 0, hand_.cols, hand_.rows);
  // hand_ is zero outside hand_box, so dilating near_box (which reads up to r beyond it,
  // inside the frame) is the dilation of the whole frame there, and zero elsewhere.
  // (OpenCV's default border leaves pixels outside the frame out of the maximum, as
  // SquareDilate's clipping does.)
  cv::Mat near_roi = near_hand_(near_box);
  hand_(near_box).copyTo(near_roi);
  cv::Mat row_pass = GrowView(&dilate_buffer_, near_box.height, near_box.width, CV_8UC1);
  SquareDilate(r, &near_roi, &row_pass);
  const float now = static_cast<float>(t - time_origin_);
  for (int y = hand_box.y; y < hand_box.y + hand_box.height; ++y) {
    const uint8_t* h = hand_.ptr<uint8_t>(y);
    const float* c = contrast_.ptr<float>(y);
    float* when = hand_time_.ptr<float>(y);
    float* how = hand_contrast_.ptr<float>(y);
    for (int x = hand_box.x; x < hand_box.x + hand_box.width; ++x)
      if (h[x]) when[x] = now, how[x] = c[x];
  }
}

bool TouchDetector::Measure(const ContrastComponent& component, const cv::Matx23d& to_surface,
                            double t, Observation* observation) const {
  const double px_area_cm2 =
      std::abs(to_surface(0, 0) * to_surface(1, 1) - to_surface(0, 1) * to_surface(1, 0)) / 100;
  if (component.area > 2 * params_.max_area_cm2 / px_area_cm2) return false;
  if (component.sign < 0 && !params_.cold_prints) return false;
  const cv::Rect& box = component.bbox;
  const int b = params_.border_px;
  if (box.x < b || box.y < b || box.x + box.width > contrast_.cols - b ||
      box.y + box.height > contrast_.rows - b)
    return false;
  // Not measurable while the hand is next to it.
  const cv::Mat labels = labeller_.labels();
  for (int y = box.y; y < box.y + box.height; ++y) {
    const int* l = labels.ptr<int>(y);
    const uint8_t* near = near_hand_.ptr<uint8_t>(y);
    for (int x = box.x; x < box.x + box.width; ++x)
      if (l[x] == component.label && near[x]) return false;
  }
  const ComponentShape shape = labeller_.Shape(contrast_, component);
  const double area_cm2 = shape.half_peak_area * px_area_cm2;
  if (area_cm2 < params_.min_area_cm2 || area_cm2 > params_.max_area_cm2) return false;
  if (shape.inertia_ratio < params_.min_inertia_ratio) return false;

  observation->px = shape.centroid;
  observation->surface_mm = {
      to_surface(0, 0) * shape.centroid.x + to_surface(0, 1) * shape.centroid.y + to_surface(0, 2),
      to_surface(1, 0) * shape.centroid.x + to_surface(1, 1) * shape.centroid.y + to_surface(1, 2)};
  observation->contrast = component.sign * component.peak;
  observation->radius_px = static_cast<float>(std::sqrt(shape.half_peak_area / CV_PI));
  // Section 4.1: a touched point showed the finger a moment ago, and keeps a good part of
  // the finger's contrast (of the same sign); an occluded one drops back at once.
  const cv::Point centre(std::clamp(cvRound(shape.centroid.x), 0, contrast_.cols - 1),
                         std::clamp(cvRound(shape.centroid.y), 0, contrast_.rows - 1));
  const float hand_time = hand_time_.at<float>(centre);
  const float hand_contrast = hand_contrast_.at<float>(centre);
  observation->hand_time = hand_time;
  const bool recent = (t - time_origin_) - hand_time <= params_.max_since_hand_s;
  const float ratio = hand_contrast != 0 ? observation->contrast / hand_contrast : 0.f;
  observation->after_hand = recent && ratio >= params_.min_hand_ratio &&
                            std::abs(observation->contrast) >= params_.report_contrast_c;
  return true;
}

void TouchDetector::Update(const Observation& o, double t, int64_t index,
                           std::vector<TouchEvent>* events) {
  Print* match = nullptr;
  double best = params_.match_mm;
  for (Print& p : prints_) {
    const double d = std::hypot(p.surface_mm.x - o.surface_mm.x, p.surface_mm.y - o.surface_mm.y);
    if (d <= best && (p.contrast > 0) == (o.contrast > 0)) best = d, match = &p;
  }
  const double since_origin = t - time_origin_;
  if (!match) {
    if (prints_.size() >= static_cast<size_t>(kMaxPrints)) {
      // Full: the print seen longest ago makes room.
      auto oldest = std::min_element(
          prints_.begin(), prints_.end(),
          [](const Print& a, const Print& b) { return a.last_seen < b.last_seen; });
      prints_.erase(oldest);
    }
    Print p;
    p.surface_mm = o.surface_mm;
    p.px = o.px;
    p.contrast = p.first_contrast = o.contrast;
    p.last_seen = since_origin;
    p.frames = 1;
    p.state = o.after_hand ? PrintState::kCandidate : PrintState::kMemory;
    prints_.push_back(p);
    match = &prints_.back();
  } else {
    // A remembered print that was under the hand since last seen and came back much
    // stronger: touched again.
    const bool covered_since = o.hand_time > match->last_seen;
    const bool refreshed =
        std::abs(o.contrast) >=
        std::abs(match->contrast) * params_.refresh_ratio + params_.refresh_margin_c;
    if (match->state != PrintState::kCandidate && o.after_hand && covered_since && refreshed) {
      match->state = PrintState::kCandidate;
      match->frames = 0;
      match->first_contrast = o.contrast;
    }
    if (match->state == PrintState::kCandidate) {
      // Residual heat only fades; a region that grows warmer is not a print (yet).
      if (std::abs(o.contrast) > std::abs(match->first_contrast) * 1.15f + 0.15f) {
        match->first_contrast = o.contrast;
        match->frames = 0;
      }
      if (!o.after_hand) match->state = PrintState::kMemory;
      ++match->frames;
    }
    match->surface_mm = o.surface_mm;
    match->px = o.px;
    match->contrast = o.contrast;
    match->last_seen = since_origin;
  }
  if (match->state == PrintState::kCandidate && match->frames >= params_.confirm_frames) {
    match->state = PrintState::kReported;
    events->push_back({index, t, o.px, o.surface_mm, o.radius_px, o.contrast});
  }
}

void TouchDetector::Forget(double t) {
  const double now = t - time_origin_;
  prints_.erase(std::remove_if(prints_.begin(), prints_.end(),
                               [&](const Print& p) {
                                 const cv::Point c(
                                     std::clamp(cvRound(p.px.x), 0, hand_time_.cols - 1),
                                     std::clamp(cvRound(p.px.y), 0, hand_time_.rows - 1));
                                 const double hidden = hand_time_.at<float>(c);
                                 return now - std::max(p.last_seen, hidden) > params_.forget_s;
                               }),
                prints_.end());
}

void TouchDetector::Process(const cv::Mat& frame, double t, int64_t index,
                            const cv::Matx23d& image_to_surface, std::vector<TouchEvent>* events) {
  events->clear();
  if (frame.type() != CV_16UC1) throw InputError("thermal frames must be 16-bit centikelvin");
  Prepare(frame);
  if (!started_) time_origin_ = t, started_ = true;
  const float surface = SurfaceTemperature(frame);
  frame.convertTo(contrast_raw_, CV_32F, 0.01, -surface * 0.01);
  blur_.Apply(contrast_raw_, &contrast_);  // cv::blur 3x3, BORDER_REPLICATE
  labeller_.Label(contrast_, static_cast<float>(params_.min_contrast_c), &components_);
  MarkHand(t);
  observations_.clear();
  Observation o;
  for (const ContrastComponent& c : components_)
    if (Measure(c, image_to_surface, t, &o)) observations_.push_back(o);
  for (const Observation& obs : observations_) Update(obs, t, index, events);
  Forget(t);
}

}  // namespace handar
