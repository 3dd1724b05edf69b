#include "thermal/kurz_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/features2d.hpp>

#include "core/errors.h"

namespace handar {

void KurzDetectorParams::CheckConsistency(const std::string& section) const {
  if (t1_fraction >= t2_fraction)
    throw InputError("config: " + section + ".t1_fraction must be below t2_fraction");
  if (min_area_cm2 >= max_area_cm2)
    throw InputError("config: " + section + ".min_area_cm2 must be below max_area_cm2");
}

KurzDetector::KurzDetector(const KurzDetectorParams& params, double mm_per_px)
    : params_(params), mm_per_px_(mm_per_px), histogram_(256) {
  ValidateParams(params_, "kurz");
  if (!(mm_per_px > 0)) throw InputError("the surface scale (mm per px) must be positive");
}

void KurzDetector::Detect(const cv::Mat& frame, std::vector<ThermalBlob>* blobs) {
  blobs->clear();
  CV_Assert(frame.type() == CV_16UC1);
  // One byte per pixel over span_c degrees, starting just below the coldest pixels.
  double lowest = 0;
  cv::minMaxLoc(frame, &lowest);
  const double levels_per_ck = 255.0 / (params_.span_c * 100);
  frame.convertTo(bytes_, CV_8U, levels_per_ck, -lowest * levels_per_ck);

  std::fill(histogram_.begin(), histogram_.end(), 0);
  for (int y = 0; y < bytes_.rows; ++y) {
    const uint8_t* row = bytes_.ptr<uint8_t>(y);
    for (int x = 0; x < bytes_.cols; ++x) ++histogram_[row[x]];
  }
  int t_min = 0, t_max = 255;
  while (t_min < 255 && histogram_[t_min] < params_.extreme_pixels) ++t_min;
  while (t_max > 0 && histogram_[t_max] < params_.extreme_pixels) --t_max;
  if (t_max <= t_min) return;
  const double t1 = (1 - params_.t1_fraction) * t_min + params_.t1_fraction * t_max;
  const double t2 = (1 - params_.t2_fraction) * t_min + params_.t2_fraction * t_max;

  cv::SimpleBlobDetector::Params blob;
  blob.minThreshold = static_cast<float>(t1);
  blob.maxThreshold = static_cast<float>(t2) + 1e-3f;
  blob.thresholdStep = static_cast<float>(std::max((t2 - t1) / params_.threshold_steps, 1e-3));
  blob.minRepeatability = static_cast<size_t>(params_.min_repeatability);
  blob.filterByColor = true;
  blob.blobColor = 255;
  blob.filterByArea = true;
  const double px_area_cm2 = mm_per_px_ * mm_per_px_ / 100;
  blob.minArea = static_cast<float>(params_.min_area_cm2 / px_area_cm2);
  blob.maxArea = static_cast<float>(params_.max_area_cm2 / px_area_cm2);
  blob.filterByCircularity = true;
  blob.minCircularity = static_cast<float>(params_.min_circularity);
  blob.filterByInertia = false;
  blob.filterByConvexity = false;
  cv::SimpleBlobDetector::create(blob)->detect(bytes_, keypoints_);

  const double ck_per_level = 1.0 / levels_per_ck;
  for (const cv::KeyPoint& k : keypoints_) {
    const cv::Point2f c = k.pt;
    if (c.x < params_.border_px || c.y < params_.border_px ||
        c.x > frame.cols - 1 - params_.border_px || c.y > frame.rows - 1 - params_.border_px)
      continue;
    const uint8_t peak = bytes_.at<uint8_t>(cvRound(c.y), cvRound(c.x));
    blobs->push_back({c, k.size / 2, static_cast<float>((peak - t_min) * ck_per_level / 100)});
  }
  if (params_.single_blob && blobs->size() > 1) blobs->clear();
}

void BlobEventGrouper::Process(const std::vector<ThermalBlob>& blobs, double t, int64_t frame,
                               double mm_per_px, std::vector<TouchEvent>* events) {
  events->clear();
  seen_.erase(
      std::remove_if(seen_.begin(), seen_.end(), [&](const Seen& s) { return t - s.t > gap_s_; }),
      seen_.end());
  for (const ThermalBlob& blob : blobs) {
    bool known = false;
    for (Seen& s : seen_)
      if (std::hypot(s.px.x - blob.center.x, s.px.y - blob.center.y) <= radius_px_) {
        s = {blob.center, t};
        known = true;
      }
    if (known) continue;
    seen_.push_back({blob.center, t});
    events->push_back({frame, t, blob.center,
                       cv::Point2d(blob.center.x * mm_per_px, blob.center.y * mm_per_px),
                       blob.radius_px, blob.contrast_c});
  }
}

}  // namespace handar
