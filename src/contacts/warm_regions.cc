#include "contacts/warm_regions.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"

namespace handar {

WarmRegionDetector::WarmRegionDetector(const WarmRegionParams& params) : params_(params) {
  ValidateParams(params_, "contact_regions");
}

void WarmRegionDetector::Process(const cv::Mat& celsius, const cv::Mat& object_mask,
                                 std::vector<WarmRegion>* regions, double* object_c) {
  CV_Assert(celsius.type() == CV_32F && object_mask.type() == CV_8U &&
            celsius.size() == object_mask.size());
  regions->clear();
  // The object's own temperature: the median of its inner pixels (prints cover little of it).
  const int e = params_.object_erode_px;
  if (e > 0)
    cv::erode(object_mask, core_,
              cv::getStructuringElement(cv::MORPH_RECT, {2 * e + 1, 2 * e + 1}));
  else
    object_mask.copyTo(core_);
  samples_.clear();
  for (int y = 0; y < celsius.rows; ++y) {
    const float* t = celsius.ptr<float>(y);
    const uint8_t* m = core_.ptr<uint8_t>(y);
    for (int x = 0; x < celsius.cols; ++x)
      if (m[x]) samples_.push_back(t[x]);
  }
  if (samples_.empty()) {
    if (object_c) *object_c = 0;
    return;
  }
  auto middle = samples_.begin() + static_cast<std::ptrdiff_t>(samples_.size() / 2);
  std::nth_element(samples_.begin(), middle, samples_.end());
  const float object = *middle;
  if (object_c) *object_c = object;

  // Contrast on the object only, so the background never forms a region.
  cv::subtract(celsius, cv::Scalar(object), contrast_);
  contrast_.setTo(0, object_mask == 0);
  blur_.Apply(contrast_, &smoothed_);  // cv::blur 3x3, BORDER_REPLICATE, without its allocations
  components_.Label(smoothed_, static_cast<float>(params_.min_contrast_c), &found_);
  for (const ContrastComponent& c : found_) {
    if (c.sign < 0 || c.peak < params_.min_peak_c) continue;
    const ComponentShape shape = components_.Shape(smoothed_, c);
    if (shape.half_peak_area < params_.min_area_px) continue;
    if (shape.inertia_ratio < params_.min_inertia_ratio) continue;
    WarmRegion r;
    r.center = shape.centroid;
    r.area_px = shape.half_peak_area;
    r.radius_px = std::sqrt(shape.half_peak_area / M_PI);
    r.peak_c = c.peak;
    regions->push_back(r);
  }
}

}  // namespace handar
