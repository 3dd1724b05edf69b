#include "app/ar_view.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgproc.hpp>

namespace handar {
namespace {

constexpr double kLitSeconds = 0.6;  // a pressed widget stays lit this long
const cv::Scalar kGreen(0, 255, 0), kRed(0, 0, 255), kYellow(0, 255, 255), kWhite(255, 255, 255);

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

ArView::ArView(RenderContext* context, const CameraModel& camera,
               const std::vector<std::string>& models, double model_size_mm)
    : renderer_(context),
      intrinsics_{camera.fx(), camera.fy(), camera.cx(), camera.cy(), camera.image_size.width,
                  camera.image_size.height} {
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
  if (pose.tracked) {
    const LoadedModel& m = models_[current_];
    renderer_.DrawModel(*m.gpu, *m.pose,
                        PoseMatrix(pose.rvec, pose.tvec) * pipeline.model_transform().Matrix() *
                            m.on_palm);
  }
  overlay_.Clear();
  AddHandOverlays(pipeline, options);
  if (!pipeline.widgets().widgets.empty()) AddWidgetPanel(pipeline);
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
                         std::string(kFingerNames[static_cast<int>(tip.finger)].substr(0, 1)), 12,
                         kWhite);
    }
  }
  const HandPose& pose = pipeline.pose();
  if (options.axes && pose.tracked) overlay_.AddAxes(intrinsics_, pose.rvec, pose.tvec, 40, 2);
}

// The layout drawn flat in the lower right corner, 1 px per mm (the surface's place in
// the camera image is not known without the visible-thermal calibration).
void ArView::AddWidgetPanel(const ArPipeline& pipeline) {
  const WidgetLayout& layout = pipeline.widgets();
  for (const WidgetPress& press : pipeline.presses()) lit_.emplace_back(press.widget, press.t);
  const double now = pipeline.touches().empty() ? -1 : pipeline.touches().back().t;
  double right = 0, bottom = 0;
  for (const Widget& w : layout.widgets)
    right = std::max(right, w.rect_mm.br().x), bottom = std::max(bottom, w.rect_mm.br().y);
  double left = right, top = bottom;
  for (const Widget& w : layout.widgets)
    left = std::min(left, w.rect_mm.x), top = std::min(top, w.rect_mm.y);
  const double scale = std::min(1.5, 120.0 / std::max(1.0, bottom - top));
  const cv::Point2d origin(intrinsics_.width - 10 - (right - left) * scale,
                           intrinsics_.height - 10 - (bottom - top) * scale);
  for (const Widget& w : layout.widgets) {
    bool lit = false;
    for (const auto& [id, t] : lit_) lit = lit || id == w.id;
    const cv::Point2f a(origin.x + (w.rect_mm.x - left) * scale,
                        origin.y + (w.rect_mm.y - top) * scale);
    const cv::Point2f b(a.x + w.rect_mm.width * scale, a.y + w.rect_mm.height * scale);
    outline_.assign({a, {b.x, a.y}, b, {a.x, b.y}});
    overlay_.AddPolyline(outline_, true, lit ? 3.f : 1.f, lit ? kGreen : kWhite, 0.8f);
    overlay_.AddText({a.x + 3, b.y - 4}, w.label.empty() ? w.id : w.label, 13,
                     lit ? kGreen : kWhite);
  }
  // Presses fade after kLitSeconds of thermal time.
  if (now >= 0)
    lit_.erase(std::remove_if(lit_.begin(), lit_.end(),
                              [&](const auto& p) { return now - p.second > kLitSeconds; }),
               lit_.end());
  if (lit_.size() > 8) lit_.erase(lit_.begin(), lit_.end() - 8);
}

void ArView::AddHud(const ArPipeline& pipeline, const HudFigures& hud) {
  const HandPose& pose = pipeline.pose();
  std::snprintf(text_, sizeof text_, "%.1f fps  %.1f ms  latency %.1f ms", hud.fps,
                hud.processing_ms, hud.latency_ms);
  hud_line_ = text_;  // into a string that keeps its capacity: no allocation per frame
  overlay_.AddText({8, 20}, hud_line_, 16, kWhite);
  hud_line_ = pose.tracked ? std::string_view("tracked") : PoseStatusName(pose.status);
  overlay_.AddText({8, 40}, hud_line_, 16, pose.tracked ? kGreen : kRed);
  const auto& active = pipeline.active_gesture();
  std::snprintf(text_, sizeof text_, "gesture: %s  scale %.2f  model %s",
                active ? active->c_str() : "-", pipeline.model_transform().scale,
                models_[current_].name.c_str());
  hud_line_ = text_;
  overlay_.AddText({8, 60}, hud_line_, 16, active ? kYellow : kWhite);
  if (!hud.note.empty()) overlay_.AddText({8, 80}, hud.note, 16, kYellow);
}

}  // namespace handar
