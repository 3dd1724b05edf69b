#include "gesture/hand_template.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace handar {

HandNormalizer::HandNormalizer(const HandTemplateParams& params) : params_(params) {
  ValidateParams(params_, "template");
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
    // 4 fractional bits for fillPoly: the outline keeps its sub-pixel shape.
    outline[i] =
        cv::Point(cvRound(16 * (to_window(0, 0) * p.x + to_window(0, 1) * p.y + to_window(0, 2))),
                  cvRound(16 * (to_window(1, 0) * p.x + to_window(1, 1) * p.y + to_window(1, 2))));
  }
  mask_.create(size, size, CV_8UC1);
  mask_.setTo(0);
  const cv::Point* points = outline.data();
  const int count = static_cast<int>(outline.size());
  cv::fillPoly(mask_, &points, &count, 1, 255, cv::LINE_8, 4);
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
    tips_.setTo(0);
    const double radius = params_.tip_radius * r * scale;
    for (const Fingertip& tip : hand.fingertips) {
      const cv::Point2d p = tip.position;
      const cv::Point mark(
          cvRound(16 * (to_window(0, 0) * p.x + to_window(0, 1) * p.y + to_window(0, 2))),
          cvRound(16 * (to_window(1, 0) * p.x + to_window(1, 1) * p.y + to_window(1, 2))));
      cv::circle(tips_, mark, cvRound(16 * radius), 1.0, cv::FILLED, cv::LINE_8, 4);
    }
    cv::scaleAdd(tips_, params_.tip_weight, *normalized, *normalized);
    *normalized *= 1.0 / (1.0 + params_.tip_weight);
  }
  if (params_.blur_sigma > 0)
    cv::GaussianBlur(*normalized, *normalized, cv::Size(), params_.blur_sigma);
}

bool PearsonForm(const cv::Mat& image, cv::Mat* form) {
  CV_Assert(image.type() == CV_32F);
  image.reshape(1, 1).copyTo(*form);
  const cv::Scalar mean = cv::mean(*form);
  cv::subtract(*form, mean, *form);
  const double norm = cv::norm(*form);
  if (norm < 1e-9) return false;
  *form *= 1.0 / norm;
  return true;
}

}  // namespace handar
