#include "bench/pose_bench.h"

#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "core/paths.h"

namespace handar {
namespace {

// A hand turning and drifting in front of a 640x480 camera, 120 frames of observations.
std::vector<PoseObservation> Sequence(const HandModel& model, const CameraModel& camera,
                                      bool outlier) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.7);
  std::vector<cv::Point3d> object;
  for (const auto& p : model.fingertips) object.emplace_back(p.x(), p.y(), p.z());
  object.emplace_back(0, 0, 0);
  std::vector<PoseObservation> frames;
  for (int f = 0; f < 120; ++f) {
    const double a = 0.02 * f;
    const cv::Vec3d rvec(M_PI + 0.3 * std::sin(a), 0.3 * std::cos(a), 0.2 * a);
    const cv::Vec3d tvec(20 * std::sin(a), 10 * std::cos(a), 450);
    std::vector<cv::Point2d> px;
    cv::projectPoints(object, rvec, tvec, camera.camera_matrix, camera.distortion, px);
    PoseObservation obs;
    for (int i = 0; i < kPosePoints; ++i) {
      obs.points[i] = cv::Point2f(px[i].x + noise(rng), px[i].y + noise(rng));
      obs.present[i] = true;
    }
    if (outlier) obs.points[f % 5] += cv::Point2f(30, -25);
    frames.push_back(obs);
  }
  return frames;
}

void EstimatePose(benchmark::State& state, const HandPoseParams& params, bool outlier) {
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  camera.image_size = {640, 480};
  const HandModel model = LoadHandModel(DataPath(kDefaultHandModel));
  const std::vector<PoseObservation> frames = Sequence(model, camera, outlier);
  HandPoseEstimator estimator(params, model, camera);
  HandPose pose;
  size_t f = 0;
  double t = 0;
  for (auto _ : state) {
    estimator.Process(t, frames[f], &pose);
    benchmark::DoNotOptimize(pose);
    f = (f + 1) % frames.size();
    t += 1.0 / 30;
  }
}

}  // namespace

void RegisterPoseBenchmarks(const HandPoseParams& params, int repetitions) {
  for (const bool outlier : {false, true}) {
    benchmark::RegisterBenchmark(
        outlier ? "pose/one_outlier" : "pose/clean",
        [params, outlier](benchmark::State& state) { EstimatePose(state, params, outlier); })
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(repetitions)
        ->ReportAggregatesOnly(true)
        ->MinTime(0.2);
  }
}

}  // namespace handar
