#include "vision/hand_features.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace handar {

HandFeatureExtractor::HandFeatureExtractor(const HandFeatureParams& params)
    : params_(params),
      segmenter_(params.skin),
      extractor_(params.hands),
      fingertips_(params.fingertips),
      identifier_(params.identity) {}

void HandFeatureExtractor::Process(const cv::Mat& bgr, std::vector<Hand>* hands) {
  CV_Assert(bgr.type() == CV_8UC3 && !bgr.empty());
  const cv::Mat* input = &bgr;
  scale_ = 1;
  if (bgr.rows < params_.min_working_rows) {
    scale_ = std::ceil(static_cast<double>(params_.min_working_rows) / bgr.rows);
    cv::resize(bgr, working_, cv::Size(), scale_, scale_, cv::INTER_LINEAR);
    input = &working_;
  }
  segmenter_.Process(*input, &mask_);
  extractor_.Process(mask_, hands);
  for (int i = 0; i < static_cast<int>(hands->size()); ++i) {
    Hand& hand = (*hands)[i];
    fingertips_.Process(extractor_.region(i), input->size(), &hand);
    if (segmenter_.params().adaptive && i == 0) {
      // The confident core: well inside the palm, away from edges and shadows.
      extractor_.CoreMask(i, 0.5, hand.palm_radius, &core_);
      segmenter_.Adapt(*input, core_, hand.bbox.tl() - cv::Point(1, 1));
    }
  }
  identifier_.Process(hands);
  for (Hand& hand : *hands) ToInputCoordinates(&hand);
}

void HandFeatureExtractor::ToInputCoordinates(Hand* hand) const {
  if (scale_ == 1) return;
  const float s = static_cast<float>(1 / scale_);
  // Pixel centres map as (x + 0.5) / s - 0.5 between integer scalings.
  auto map = [&](cv::Point2f p) {
    return (p + cv::Point2f(0.5f, 0.5f)) * s - cv::Point2f(0.5f, 0.5f);
  };
  for (cv::Point& p : hand->contour)
    p = cv::Point(cvRound((p.x + 0.5f) * s - 0.5f), cvRound((p.y + 0.5f) * s - 0.5f));
  hand->bbox = cv::Rect(cvRound(hand->bbox.x * s), cvRound(hand->bbox.y * s),
                        std::max(1, cvRound(hand->bbox.width * s)),
                        std::max(1, cvRound(hand->bbox.height * s)));
  hand->area *= s * s;
  hand->palm_center = map(hand->palm_center);
  hand->palm_radius *= s;
  for (Fingertip& tip : hand->fingertips) {
    tip.position = map(tip.position);
    tip.width *= s;
  }
}

}  // namespace handar
