#include "synth/hand_model_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "core/errors.h"

namespace handar {
namespace {

Eigen::Vector3d ToEigen(const cv::Vec3d& v) { return {v[0], v[1], v[2]}; }

Eigen::Matrix3d RotationFromRvec(const cv::Vec3d& rvec) {
  const double angle = cv::norm(rvec);
  if (!(angle > 0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, ToEigen(rvec) / angle).toRotationMatrix();
}

// Sums of the normal equations of the point nearest to weighted rays.
struct RaySums {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int rays = 0;
  void Add(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double weight) {
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - direction * direction.transpose();
    a += weight * across;
    b += weight * across * origin;
    ++rays;
  }
};

}  // namespace

HandModelFit FitHandModelToDetector(const SynthParams& synth, const HandFeatureParams& features,
                                    const HandModelFitSpec& spec) {
  SynthParams params = synth;
  params.sequence = "smooth";
  params.gesture.clear();  // the left marker hand
  SceneGenerator generator(params, spec.seed);
  HandFeatureExtractor extractor(features);
  const CameraIntrinsics& k = generator.camera();
  std::array<RaySums, 5> sums;
  struct Seen {
    int finger;
    cv::Point2f tip;
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
  };
  std::vector<Seen> seen;
  cv::Mat frame, mask;
  FrameTruth truth;
  std::vector<Hand> hands;
  for (int v = 0; v < spec.views; ++v) {
    generator.Render(v * spec.frame_step, &frame, &mask, &truth);
    if (truth.hands.empty() || !truth.hands[0].in_view) continue;
    const HandTruth& hand_truth = truth.hands[0];
    extractor.Process(frame, &hands);
    const Hand* hand = nullptr;
    for (const Hand& h : hands)
      if (h.side == HandSide::kLeft || hands.size() == 1) hand = &h;
    if (!hand) continue;
    const Eigen::Matrix3d r = RotationFromRvec(hand_truth.rvec);
    const Eigen::Vector3d t = ToEigen(hand_truth.tvec);
    const Eigen::Vector3d centre = -r.transpose() * t;  // the camera in the hand frame
    for (const Fingertip& tip : hand->fingertips) {
      int finger = -1;
      double nearest = spec.match_px;
      for (int f = 0; f < 5; ++f) {
        const double d = cv::norm(cv::Point2d(tip.position) - hand_truth.fingertips_2d[f]);
        if (hand_truth.visible[f] && d < nearest) nearest = d, finger = f;
      }
      if (finger < 0) continue;
      const Eigen::Vector3d ray((tip.position.x - k.cx) / k.fx, (tip.position.y - k.cy) / k.fy, 1);
      // Weighted by 1/depth^2, distances to the rays are pixel errors over the focal length.
      const cv::Point3d p = hand_truth.fingertips_3d[finger];
      const double depth = (r * Eigen::Vector3d(p.x, p.y, p.z) + t).z();
      sums[finger].Add(centre, (r.transpose() * ray).normalized(), 1.0 / (depth * depth));
      seen.push_back({finger, tip.position, r, t});
    }
  }
  HandModelFit fit;
  fit.model.palm_center = Eigen::Vector3d::Zero();
  for (int f = 0; f < 5; ++f) {
    if (sums[f].rays < 10)
      throw InputError("hand model fit: finger " + std::to_string(f) + " detected in " +
                       std::to_string(sums[f].rays) + " views, fewer than 10");
    fit.model.fingertips[f] = sums[f].a.ldlt().solve(sums[f].b);
    fit.rays[f] = sums[f].rays;
  }
  std::array<double, 5> sum{};
  for (const Seen& s : seen) {
    const Eigen::Vector3d x = s.rotation * fit.model.fingertips[s.finger] + s.translation;
    const double du = k.fx * x.x() / x.z() + k.cx - s.tip.x;
    const double dv = k.fy * x.y() / x.z() + k.cy - s.tip.y;
    sum[s.finger] += du * du + dv * dv;
  }
  for (int f = 0; f < 5; ++f) fit.rms_px[f] = std::sqrt(sum[f] / fit.rays[f]);
  return fit;
}

}  // namespace handar
