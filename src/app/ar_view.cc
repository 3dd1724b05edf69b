#include "app/ar_view.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgproc.hpp>

namespace handar {
namespace {

const cv::Scalar kGreen(0, 255, 0), kRed(0, 0, 255), kYellow(0, 255, 255), kWhite(255, 255, 255),
    kAmber(0, 200, 255);

}  // namespace

cv::Matx44d ModelOnPalm(const GltfModel& model, double size_mm) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const GltfMesh& mesh : model.meshes)
    for (const GltfPrimitive& p : mesh.primitives) lo = glm::min(lo, p.min), hi = glm::max(hi, p.max);
  const glm::vec3 extent = hi - lo;
  const double largest = std::max({extent.x, extent.y, extent.z, 1e-6f});
  const double s = size_mm / largest;
  const double cx = (lo.x + hi.x) / 2, cz = (lo.z + hi.z) / 2;
  // hand = s * Rx(90°) * (model - base): x → x, y → z, z → -y.
  return cv::Matx44d(s, 0, 0, -s * cx,    //
                     0, 0, -s, s * cz,    //
                     0, s, 0, -s * lo.y,  //
                     0, 0, 0, 1);
}

namespace {

RendererOptions WithSamples(int samples) {
  RendererOptions options;
  options.msaa_samples = samples;
  return options;
}

}  // namespace

ArView::ArView(RenderContext* context, const CameraModel& camera,
               const std::vector<std::string>& models, double model_size_mm,
               const RenderParams& render, const HandOccluderParams& occlusion)
    : renderer_(context, WithSamples(render.msaa_samples)),
      camera_(camera),
      intrinsics_{camera.fx(), camera.fy(), camera.cx(), camera.cy(), camera.image_size.width,
                  camera.image_size.height},
      render_(render),
      occluder_(occlusion, MakePalmRelief(HandSide::kLeft)),
      widget_view_(intrinsics_) {
  renderer_.SetCamera(intrinsics_, 10, 10000);  // mm
  for (const std::string& path : models) {
    LoadedModel m;
    m.name = std::filesystem::path(path).stem().string();
    m.gltf = std::make_unique<GltfModel>(LoadGltf(path));
    m.gpu = renderer_.Upload(*m.gltf);
    m.pose = std::make_unique<ModelPose>(*m.gltf);
    m.on_palm = ModelOnPalm(*m.gltf, model_size_mm);
    models_.push_back(std::move(m));
  }
  if (models_.empty()) throw InputError("no model to draw");
}

void ArView::Draw(const cv::Mat& frame, const ArPipeline& pipeline, const ViewOptions& options,
                  const HudFigures& hud) {
  const cv::Mat* background = &frame;
  if (options.mask && !pipeline.skin_mask().empty()) {
    cv::resize(pipeline.skin_mask(), mask_full_, frame.size(), 0, 0, cv::INTER_NEAREST);
    frame.copyTo(tinted_);
    tinted_.setTo(cv::Scalar(255, 0, 255), mask_full_);
    cv::addWeighted(frame, 0.5, tinted_, 0.5, 0, tinted_);
    background = &tinted_;
  }
  renderer_.BeginFrame(*background);
  const HandPose& pose = pipeline.pose();
  if (pose.drawn() && pose.opacity > 0) {  // a held pose fades out across the hold
    const LoadedModel& m = models_[current_];
    // The model stands on the palm's skin, palm_surface_mm above the hand frame's origin.
    const cv::Matx44d hand_to_camera =
        PoseMatrix(pose.rvec, pose.tvec) * PoseMatrix({0, 0, 0}, {0, 0, render_.palm_surface_mm});
    if (occluder_.enabled()) {
      occluder_.Build(pipeline.hands(), pipeline.marker_hand(),
                      HandOccluder::Plane{pose.rvec, pose.tvec, render_.palm_surface_mm,
                                          pose.tracked()},
                      camera_);
      renderer_.SetOccluder(occluder_.depth(), occluder_.coverage());
    }
    if (render_.contact_shadow > 0) {
      // The shadow of the model at its scale and offset, unturned: it stays on the palm.
      ModelTransform flat = pipeline.model_transform();
      flat.rotation = cv::Matx33d::eye();
      renderer_.DrawContactShadow(*m.gpu, *m.pose, hand_to_camera * flat.Matrix() * m.on_palm,
                                  static_cast<float>(render_.contact_shadow * pose.opacity));
    }
    renderer_.DrawModel(*m.gpu, *m.pose,
                        hand_to_camera * pipeline.model_transform().Matrix() * m.on_palm,
                        static_cast<float>(pose.opacity));
  }
  overlay_.Clear();
  AddHandOverlays(pipeline, options);
  widget_view_.Add(pipeline.widgets(), pipeline.surface() ? &*pipeline.surface() : nullptr,
                   pipeline.presses(), pipeline.touches(), pipeline.frame_t(), &overlay_);
  if (options.hud) AddHud(pipeline, hud);
  renderer_.DrawOverlay(overlay_);
  renderer_.EndFrame();
}

void ArView::AddHandOverlays(const ArPipeline& pipeline, const ViewOptions& options) {
  for (const Hand& hand : pipeline.hands()) {
    const bool marker = &hand == pipeline.marker_hand();
    const cv::Scalar color = marker ? kYellow : cv::Scalar(255, 200, 0);
    if (options.contour) {
      outline_.assign(hand.contour.begin(), hand.contour.end());
      overlay_.AddPolyline(outline_, true, 1.5f, color);
    }
    if (!options.fingertips) continue;
    for (const Fingertip& tip : hand.fingertips) {
      overlay_.AddPoint(tip.position, 4, color);
      if (tip.finger != Finger::kUnknown)
        overlay_.AddText(tip.position + cv::Point2f(5, -5),
                         kFingerNames[static_cast<int>(tip.finger)].substr(0, 1), 12, kWhite);
    }
  }
  const HandPose& pose = pipeline.pose();
  if (options.axes && pose.drawn()) overlay_.AddAxes(intrinsics_, pose.rvec, pose.tvec, 40, 2);
}

void ArView::AddHud(const ArPipeline& pipeline, const HudFigures& hud) {
  const HandPose& pose = pipeline.pose();
  std::snprintf(text_, sizeof text_, "%.1f fps  %.1f ms  latency %.1f ms", hud.fps,
                hud.processing_ms, hud.latency_ms);
  hud_line_ = text_;  // into a string that keeps its capacity: no allocation per frame
  overlay_.AddText({8, 20}, hud_line_, 16, kWhite);
  const std::string_view status = pose.tracked() ? "tracked" : PoseStatusName(pose.status);
  std::snprintf(text_, sizeof text_, "%s%.*s", pose.state == PoseState::kHeld ? "held: " : "",
                static_cast<int>(status.size()), status.data());
  hud_line_ = text_;
  overlay_.AddText({8, 40}, hud_line_, 16,
                   pose.tracked() ? kGreen : pose.drawn() ? kAmber : kRed);
  const auto& active = pipeline.active_gesture();
  std::snprintf(text_, sizeof text_, "gesture: %s  scale %.2f  model %s",
                active ? active->c_str() : "-", pipeline.model_transform().scale,
                models_[current_].name.c_str());
  hud_line_ = text_;
  overlay_.AddText({8, 60}, hud_line_, 16, active ? kYellow : kWhite);
  float y = 80;
  if (!pipeline.widgets().widgets.empty()) {
    overlay_.AddText({8, y}, widget_view_.placement(), 16,
                     widget_view_.on_surface() ? kWhite : kYellow);
    y += 20;
  }
  if (!hud.note.empty()) {
    overlay_.AddText({8, y}, hud.note, 16, kYellow);
    y += 20;
  }
  if (!hud.recording.empty()) overlay_.AddText({8, y}, hud.recording, 16, kAmber);
}

}  // namespace handar
