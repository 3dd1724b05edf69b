#include "synth/silhouette.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace handar {
namespace {

constexpr int kShift = 4;  // OpenCV drawing with 4 fractional bits
constexpr double kOne = 1 << kShift;

struct FingerShape {
  cv::Point2d base;  // hand-local, palm radii, y toward the fingers, x toward the thumb
  double angle_deg;  // from the hand axis, positive toward the thumb
  double length;     // base to tip-circle centre, palm radii
  double width;      // palm radii
};

// Proportions of an adult hand, in palm radii (thumb→little).
const std::array<FingerShape, 5> kFingers = {{
    {{0.70, -0.30}, 58, 1.35, 0.50},
    {{0.56, 0.85}, 9, 1.75, 0.42},
    {{0.19, 0.92}, 1, 1.95, 0.43},
    {{-0.19, 0.88}, -7, 1.80, 0.41},
    {{-0.54, 0.76}, -16, 1.40, 0.37},
}};
constexpr double kFoldedLength = 0.35;  // a folded finger leaves a knuckle stub

cv::Point Fixed(cv::Point2d p) { return cv::Point(cvRound(p.x * kOne), cvRound(p.y * kOne)); }

}  // namespace

SilhouetteTruth DrawHandSilhouette(const SilhouetteSpec& spec, cv::Mat* mask) {
  if (mask->size() != spec.size || mask->type() != CV_8UC1)
    *mask = cv::Mat::zeros(spec.size, CV_8UC1);
  const double r = spec.palm_radius;
  const double a = spec.rotation_deg * M_PI / 180.0;
  const double mirror = spec.side == HandSide::kRight ? 1.0 : -1.0;
  // Hand-local (x toward the thumb, y toward the fingers) to image pixels.
  auto to_image = [&](cv::Point2d local) {
    const double x = mirror * local.x * r, y = -local.y * r;
    return spec.palm_center +
           cv::Point2d(x * std::cos(a) - y * std::sin(a), x * std::sin(a) + y * std::cos(a));
  };
  auto capsule = [&](cv::Point2d from, cv::Point2d to, double width) {
    const cv::Point2d p = to_image(from), q = to_image(to);
    const int thickness = std::max(1, cvRound(width * r));
    cv::line(*mask, Fixed(p), Fixed(q), 255, thickness, cv::LINE_8, kShift);
    cv::circle(*mask, Fixed(q), cvRound(width * r * 0.5 * kOne), 255, cv::FILLED, cv::LINE_8,
               kShift);
    cv::circle(*mask, Fixed(p), cvRound(width * r * 0.5 * kOne), 255, cv::FILLED, cv::LINE_8,
               kShift);
  };

  SilhouetteTruth truth;
  truth.palm_center = spec.palm_center;
  const cv::Point2d down = to_image({0, -1}) - spec.palm_center;
  truth.wrist_direction = down / std::hypot(down.x, down.y);

  std::vector<cv::Point> palm;
  for (int k = 0; k < 72; ++k) {
    const double t = k * 2 * M_PI / 72;
    palm.push_back(Fixed(to_image({1.0 * std::cos(t), 1.12 * std::sin(t)})));
  }
  cv::fillPoly(*mask, std::vector<std::vector<cv::Point>>{palm}, 255, cv::LINE_8, kShift);
  if (spec.forearm) {
    const double reach = spec.forearm_length > 0
                             ? spec.forearm_length
                             : 2.0 * std::hypot(spec.size.width, spec.size.height) / r;
    capsule({0, -0.6}, {0, -0.6 - reach}, 1.55);
  }
  for (int f = 0; f < 5; ++f) {
    const FingerShape& s = kFingers[f];
    const double angle = (s.angle_deg + spec.spread_deg[f]) * M_PI / 180.0;
    const cv::Point2d dir(std::sin(angle), std::cos(angle));
    const double length = spec.extended[f] ? s.length : kFoldedLength;
    const cv::Point2d end = s.base + dir * length;
    capsule(s.base, end, s.width);
    if (!spec.extended[f]) continue;
    truth.fingertips.push_back(to_image(end + dir * (0.5 * s.width)));
    truth.fingers.push_back(static_cast<Finger>(f));
  }
  return truth;
}

cv::Mat PaintSkin(const cv::Mat& mask, const cv::Mat& background, cv::Scalar skin_bgr,
                  double noise_sigma, uint64_t seed) {
  cv::Mat frame;
  cv::resize(background, frame, mask.size(), 0, 0, cv::INTER_AREA);
  frame.setTo(skin_bgr, mask);
  cv::Mat noise(mask.size(), CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, noise_sigma);
  cv::Mat wide;
  frame.convertTo(wide, CV_16SC3);
  wide += noise;
  wide.convertTo(frame, CV_8UC3);
  return frame;
}

}  // namespace handar
