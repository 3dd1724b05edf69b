#include "app/widget_view.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/calib3d.hpp>

namespace handar {
namespace {

const cv::Scalar kKey(70, 62, 56), kLitKey(60, 190, 60), kFill(0, 150, 255);
const cv::Scalar kPressedGreen(0, 255, 0), kKeyWhite(255, 255, 255), kTouch(255, 255, 0);
constexpr float kKeyAlpha = 0.85f, kFillAlpha = 0.55f;
constexpr double kFillLiftMm = 0.5;  // the slider's bar just above its track

// Height (z) of the mesh under (x, y), 0 for the plane or where the mesh is not.
double MeshHeight(const SurfaceMesh& mesh, double x, double y) {
  if (mesh.triangles.empty()) return 0;
  const auto hit = IntersectRay(mesh, {x, y, -1e6}, {0, 0, 1});
  return hit ? hit->point_mm[2] : 0;
}

// A quad of the surface plane z = `z` over `rect_mm`, in the camera.
OverlayWidget QuadAt(const cv::Rect2d& rect_mm, double z, const RigidPose& surface_to_camera) {
  OverlayWidget quad;
  const cv::Vec3d centre(rect_mm.x + rect_mm.width / 2, rect_mm.y + rect_mm.height / 2, z);
  quad.rvec = surface_to_camera.Rvec();
  quad.tvec = surface_to_camera.Apply(centre);
  quad.size = cv::Size2f(static_cast<float>(rect_mm.width), static_cast<float>(rect_mm.height));
  return quad;
}

cv::Rect2d Inset(const cv::Rect2d& r, double by) {
  const double dx = std::min(by, r.width / 4), dy = std::min(by, r.height / 4);
  return {r.x + dx, r.y + dy, r.width - 2 * dx, r.height - 2 * dy};
}

// The part of a slider's rectangle up to `value`: from the left of a wide one, from the
// bottom of a tall one (SliderValue's directions).
cv::Rect2d FilledPart(const cv::Rect2d& r, double value) {
  if (r.width >= r.height) return {r.x, r.y, r.width * value, r.height};
  return {r.x, r.y + r.height * (1 - value), r.width, r.height * value};
}

}  // namespace

OverlayWidget WidgetView::SurfaceQuad(const Widget& widget, const RigidPose& surface_to_camera,
                                      const SurfaceMesh& mesh) {
  const cv::Rect2d& r = widget.rect_mm;
  const double z = MeshHeight(mesh, r.x + r.width / 2, r.y + r.height / 2);
  return QuadAt(Inset(r, kGapMm), z, surface_to_camera);
}

// Ray casts into a mesh cost a pass over its triangles: the widgets' heights are cast once
// per layout and mesh, a touch's once when it is first drawn.
const std::vector<double>& WidgetView::Heights(const WidgetLayout& layout,
                                               const SurfaceMesh& mesh) {
  if (&layout != height_layout_ || &mesh != height_mesh_ ||
      heights_.size() != layout.widgets.size()) {
    heights_.clear();
    for (const Widget& w : layout.widgets)
      heights_.push_back(
          MeshHeight(mesh, w.rect_mm.x + w.rect_mm.width / 2, w.rect_mm.y + w.rect_mm.height / 2));
    height_layout_ = &layout;
    height_mesh_ = &mesh;
  }
  return heights_;
}

void WidgetView::Add(const WidgetLayout& layout, const SurfaceMapping* surface,
                     const std::vector<WidgetPress>& presses,
                     const std::vector<TouchEvent>& touches, double now, Overlay* overlay) {
  Remember(presses, touches, now);
  on_surface_ = surface && surface->surface_to_visible;
  if (layout.widgets.empty()) return;
  if (on_surface_)
    AddOnSurface(layout, *surface, overlay);
  else
    AddPanel(layout, overlay);
}

void WidgetView::Remember(const std::vector<WidgetPress>& presses,
                          const std::vector<TouchEvent>& touches, double now) {
  for (const TouchEvent& touch : touches)
    recent_.push_back({"", touch.t, touch.surface_mm, std::nullopt});
  for (const WidgetPress& press : presses) {
    recent_.push_back({press.widget, press.t, press.surface_mm, std::nullopt});
    if (!press.value) continue;
    auto known = std::find_if(slider_values_.begin(), slider_values_.end(),
                              [&](const auto& v) { return v.first == press.widget; });
    if (known == slider_values_.end())
      slider_values_.emplace_back(press.widget, *press.value);
    else
      known->second = *press.value;
  }
  // Presses and touches fade after kLitSeconds of frame time.
  recent_.erase(std::remove_if(recent_.begin(), recent_.end(),
                               [&](const Recent& r) { return now - r.t > kLitSeconds; }),
                recent_.end());
  if (recent_.size() > 16) recent_.erase(recent_.begin(), recent_.end() - 16);
}

bool WidgetView::Lit(const std::string& id) const {
  return std::any_of(recent_.begin(), recent_.end(),
                     [&](const Recent& r) { return r.widget == id; });
}

void WidgetView::AddOnSurface(const WidgetLayout& layout, const SurfaceMapping& surface,
                              Overlay* overlay) {
  const RigidPose& pose = *surface.surface_to_visible;
  const std::vector<double>& heights = Heights(layout, surface.mesh);
  char text[96];
  for (size_t i = 0; i < layout.widgets.size(); ++i) {
    const Widget& w = layout.widgets[i];
    const double z = heights[i];
    OverlayWidget quad = QuadAt(Inset(w.rect_mm, kGapMm), z, pose);
    const bool lit = Lit(w.id);
    quad.background = lit ? kLitKey : kKey;
    quad.alpha = kKeyAlpha;
    quad.text = w.label.empty() ? w.id : w.label;
    if (w.kind != "slider") {
      overlay->AddWidget(quad);
      continue;
    }
    const auto known = std::find_if(slider_values_.begin(), slider_values_.end(),
                                    [&](const auto& v) { return v.first == w.id; });
    if (known != slider_values_.end()) {
      std::snprintf(text, sizeof text, "%s %.2f", quad.text.c_str(), known->second);
      quad.text = text;
    }
    overlay->AddWidget(quad);
    if (known == slider_values_.end() || known->second <= 0) continue;
    const cv::Rect2d track = Inset(w.rect_mm, kGapMm);
    OverlayWidget fill = QuadAt(FilledPart(track, known->second), z - kFillLiftMm, pose);
    fill.background = kFill;
    fill.alpha = kFillAlpha;
    fill.text.clear();
    overlay->AddWidget(fill);
  }
  // Where recent touches landed on the surface, as seen by this camera.
  std::vector<cv::Point3d> points;
  for (Recent& r : recent_) {
    if (!r.widget.empty()) continue;
    if (!r.height) r.height = MeshHeight(surface.mesh, r.surface_mm.x, r.surface_mm.y);
    points.emplace_back(r.surface_mm.x, r.surface_mm.y, *r.height);
  }
  if (points.empty()) return;
  std::vector<cv::Point2d> pixels;
  const cv::Matx33d k(camera_.fx, 0, camera_.cx, 0, camera_.fy, camera_.cy, 0, 0, 1);
  cv::projectPoints(points, pose.Rvec(), pose.translation, k, cv::noArray(), pixels);
  for (const cv::Point2d& p : pixels) overlay->AddPoint(p, 4, kTouch);
}

// The layout flat in the lower right corner (the surface's place in the image unknown).
void WidgetView::AddPanel(const WidgetLayout& layout, Overlay* overlay) {
  double left = 1e30, top = 1e30, right = -1e30, bottom = -1e30;
  for (const Widget& w : layout.widgets) {
    left = std::min(left, w.rect_mm.x), top = std::min(top, w.rect_mm.y);
    right = std::max(right, w.rect_mm.br().x), bottom = std::max(bottom, w.rect_mm.br().y);
  }
  const double scale = std::min(1.5, 120.0 / std::max(1.0, bottom - top));
  const cv::Point2d origin(camera_.width - 10 - (right - left) * scale,
                           camera_.height - 10 - (bottom - top) * scale);
  for (const Widget& w : layout.widgets) {
    const bool lit = Lit(w.id);
    const cv::Point2f a(origin.x + (w.rect_mm.x - left) * scale,
                        origin.y + (w.rect_mm.y - top) * scale);
    const cv::Point2f b(a.x + w.rect_mm.width * scale, a.y + w.rect_mm.height * scale);
    outline_.assign({a, {b.x, a.y}, b, {a.x, b.y}});
    overlay->AddPolyline(outline_, true, lit ? 3.f : 1.f, lit ? kPressedGreen : kKeyWhite, 0.8f);
    std::string label = w.label.empty() ? w.id : w.label;
    for (const auto& [id, value] : slider_values_)
      if (id == w.id) label += " " + std::to_string(value).substr(0, 4);
    overlay->AddText({a.x + 3, b.y - 4}, label, 13, lit ? kPressedGreen : kKeyWhite);
  }
}

}  // namespace handar
