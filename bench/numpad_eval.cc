#include "bench/numpad_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/errors.h"
#include "synth/thermal_rig.h"
#include "thermal/surface_mapper.h"
#include "thermal/surface_target.h"
#include "thermal/widget_layout.h"

namespace handar {
namespace {

// The ArUco strip sits 15 mm above the numpad (75 x 100 mm from the origin).
SurfaceTargetSpec NumpadTarget() {
  SurfaceTargetSpec spec;
  spec.markers_x = 4;
  spec.markers_y = 1;
  spec.marker_mm = 30;
  spec.separation_mm = 10;
  spec.origin_mm = {37.5 - spec.width_mm() / 2, -45};
  return spec;
}

const cv::Rect2d kSurfaceArea(-60, -60, 195, 180);  // the sheet: strip, numpad and margin

ThermalRig CalibrateSimulatedRig(const ThermalRig& truth, const NumpadEvalOptions& options,
                                 SceneRandom* random, NumpadEvalResult* result) {
  const BoardSpec board{{8, 5}, 25.0};
  const ChessboardParams params;
  ChessboardDetector visible_detector(params, board);
  std::vector<std::vector<cv::Point2f>> visible_views, thermal_views;
  for (int i = 0; i < options.calibration_views; ++i) {
    const CalibrationPair pair =
        RenderCalibrationPair(truth, board, RandomBoardPose(truth, board, random), random);
    BoardView visible = visible_detector.Detect(pair.visible);
    OrderFromDarkCorner(pair.visible, board, &visible.corners);
    const std::vector<cv::Point2f> thermal = DetectThermalPattern(pair.thermal, board);
    if (!options.dump_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "/view%02d", i);
      cv::imwrite(options.dump_dir + name + "_visible.png", pair.visible);
      cv::imwrite(options.dump_dir + name + "_thermal.png", pair.thermal);
      std::fprintf(stderr, "view %d: visible %s, thermal %s\n", i,
                   visible.rejected.empty() ? "ok" : visible.rejected.c_str(),
                   thermal.empty() ? "not found" : "ok");
    }
    if (visible.corners.empty() || thermal.empty()) continue;
    visible_views.push_back(visible.corners);
    thermal_views.push_back(thermal);
  }
  ThermalRig rig = CalibrateThermalRig(params, board, visible_views, thermal_views,
                                       truth.visible.image_size, truth.thermal.image_size);
  result->views_used = static_cast<int>(visible_views.size());
  result->visible_rms_px = rig.visible.avg_reprojection_error;
  result->thermal_rms_px = rig.thermal.avg_reprojection_error;
  const RigidPose difference = rig.visible_to_thermal.Compose(truth.visible_to_thermal.Inverse());
  result->extrinsic_rotation_error_deg = cv::norm(difference.Rvec()) * 180 / M_PI;
  result->extrinsic_translation_error_mm =
      cv::norm(rig.visible_to_thermal.translation - truth.visible_to_thermal.translation);
  return rig;
}

cv::Point2d KeyCentre(const Widget& key) {
  return {key.rect_mm.x + key.rect_mm.width / 2, key.rect_mm.y + key.rect_mm.height / 2};
}

// One device pose whose views hold the target (visible) and the numpad (thermal).
RigidPose RandomDevicePose(const ThermalRig& truth, const SurfaceTargetSpec& target,
                           SceneRandom* random) {
  const std::vector<cv::Point3f> must_see = {{0, 0, 0}, {75, 0, 0}, {75, 100, 0}, {0, 100, 0}};
  for (;;) {
    const RigidPose pose = LookAtSurface(
        {37.5 + random->Uniform(-10, 10), 30 + random->Uniform(-10, 10)}, random->Uniform(280, 400),
        random->Uniform(0, 35), random->Uniform(0, 360), random->Uniform(-15, 15));
    std::vector<cv::Point3f> points = must_see;
    std::vector<cv::Point2f> thermal_px, visible_px;
    cv::projectPoints(points, truth.visible_to_thermal.Compose(pose).Rvec(),
                      truth.visible_to_thermal.Compose(pose).translation,
                      truth.thermal.camera_matrix, truth.thermal.distortion, thermal_px);
    const std::vector<cv::Point3f> strip = {
        {static_cast<float>(target.origin_mm.x), static_cast<float>(target.origin_mm.y), 0},
        {static_cast<float>(target.origin_mm.x + target.width_mm()),
         static_cast<float>(target.origin_mm.y + target.height_mm()), 0}};
    cv::projectPoints(strip, pose.Rvec(), pose.translation, truth.visible.camera_matrix,
                      truth.visible.distortion, visible_px);
    const auto inside = [](const std::vector<cv::Point2f>& px, cv::Size size, float margin) {
      return std::all_of(px.begin(), px.end(), [&](const cv::Point2f& p) {
        return p.x > margin && p.y > margin && p.x < size.width - margin &&
               p.y < size.height - margin;
      });
    };
    if (inside(thermal_px, truth.thermal.image_size, 12) &&
        inside(visible_px, truth.visible.image_size, 20))
      return pose;
  }
}

}  // namespace

double NumpadEvalResult::HitFraction() const {
  if (touches.empty()) return 0;
  const auto hits = std::count_if(touches.begin(), touches.end(),
                                  [](const NumpadTouch& t) { return t.hit == t.intended; });
  return static_cast<double>(hits) / static_cast<double>(touches.size());
}

NumpadEvalResult EvaluateNumpad(const NumpadEvalOptions& options) {
  if (options.runs < 1 || options.calibration_views < 3)
    throw InputError("numpad evaluation: at least 1 run and 3 calibration views");
  SceneRandom random(options.seed);
  const ThermalRig truth = SimulatedThermalRig();
  NumpadEvalResult result;
  result.estimated = CalibrateSimulatedRig(truth, options, &random, &result);
  const ThermalRig& rig = result.estimated;
  const WidgetLayout numpad = DefaultNumpad();
  const SurfaceTargetSpec target = NumpadTarget();
  const cv::Mat sheet = DrawSurfaceTarget(target, kSurfaceArea, 6.0);
  SurfaceTracker tracker(target, rig.visible);
  SurfaceMapper mapper(rig.thermal, PlaneMesh(kSurfaceArea));
  for (int run = 0; run < options.runs; ++run) {
    const RigidPose surface_to_visible = RandomDevicePose(truth, target, &random);
    const cv::Mat rendered =
        RenderPlane(truth.visible, surface_to_visible, sheet, kSurfaceArea, 90, 2) * 0.85 + 20.0;
    const cv::Mat frame = VisibleFrame(rendered, 2.0, &random);
    if (!options.dump_dir.empty())
      cv::imwrite(options.dump_dir + "/run" + std::to_string(run) + "_visible.png", frame);
    const auto tracked = tracker.Track(frame);
    if (!tracked)
      throw RuntimeFailure("numpad evaluation: surface target lost in run " + std::to_string(run));
    result.surface_reproj_px.push_back(tracked->reproj_px);
    mapper.SetSurfacePose(rig.visible_to_thermal.Compose(tracked->surface_to_camera));
    const SurfaceMapper true_mapper = [&] {
      SurfaceMapper m(truth.thermal, PlaneMesh(kSurfaceArea));
      m.SetSurfacePose(truth.visible_to_thermal.Compose(surface_to_visible));
      return m;
    }();
    for (const Widget& key : numpad.widgets) {
      const cv::Point2d centre = KeyCentre(key);
      const cv::Vec3d landed(centre.x + random.Normal(0, options.user_sigma_mm),
                             centre.y + random.Normal(0, options.user_sigma_mm), 0);
      const cv::Point2d seen = true_mapper.ProjectToThermal(landed) +
                               cv::Point2d(random.Normal(0, options.detector_sigma_px),
                                           random.Normal(0, options.detector_sigma_px));
      NumpadTouch touch;
      touch.run = run;
      touch.intended = key.id;
      const auto hit = mapper.MapPixel(seen);
      if (!hit) {
        touch.mapping_error_mm = touch.centre_error_mm = INFINITY;
      } else {
        const cv::Point2d mapped(hit->point_mm[0], hit->point_mm[1]);
        if (const Widget* w = HitTest(numpad, mapped)) touch.hit = w->id;
        touch.mapping_error_mm = cv::norm(mapped - cv::Point2d(landed[0], landed[1]));
        touch.centre_error_mm = cv::norm(mapped - centre);
      }
      result.touches.push_back(touch);
    }
  }
  return result;
}

std::string FormatNumpadResult(const NumpadEvalResult& r) {
  std::vector<double> mapping, centre;
  for (const auto& t : r.touches) {
    mapping.push_back(t.mapping_error_mm);
    centre.push_back(t.centre_error_mm);
  }
  const auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  };
  const auto max = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  char text[1024];
  std::snprintf(text, sizeof text,
                "calibration: %d view pairs, RMS visible %.3f px, thermal %.3f px, stereo %.3f px; "
                "extrinsics off by %.3f deg, %.2f mm\n"
                "surface target RMS %.3f px (mean over runs)\n"
                "numpad: %zu touches, %.1f %% on the intended key\n"
                "mapping error (vs the landed finger): mean %.2f mm, max %.2f mm\n"
                "distance to the key centre: mean %.2f mm, max %.2f mm\n",
                r.views_used, r.visible_rms_px, r.thermal_rms_px, r.estimated.stereo_rms_px,
                r.extrinsic_rotation_error_deg, r.extrinsic_translation_error_mm,
                mean(r.surface_reproj_px), r.touches.size(), 100 * r.HitFraction(), mean(mapping),
                max(mapping), mean(centre), max(centre));
  std::string out = text;
  for (const auto& t : r.touches)
    if (t.hit != t.intended)
      out += "  run " + std::to_string(t.run) + ": key " + t.intended + " landed on " +
             (t.hit.empty() ? std::string("no key") : t.hit) + "\n";
  return out;
}

}  // namespace handar
