// The widget layout in the AR view, "rendered in AR on the surface" (Kurz, Thermal Touch,
// and the spray-on GUIs of section 6). With the surface's pose in the visible camera each
// button and slider is a textured quad lying in the surface plane where the widget is on
// the real surface, drawn by the renderer with depth, so the camera's perspective applies
// and a model in front hides it. Without a pose the layout is drawn flat in the frame's
// lower right corner. Pressed widgets stay lit for a moment, a slider shows its last value
// (a filled bar and the number), and recent touches are marked where they landed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/ar_pipeline.h"
#include "render/overlay.h"
#include "thermal/surface_mapper.h"
#include "thermal/widget_layout.h"

namespace handar {

class WidgetView {
 public:
  static constexpr double kLitSeconds = 0.6;  // a pressed widget stays lit this long
  static constexpr double kGapMm = 1.0;       // drawn inset on each side: keys stay apart

  explicit WidgetView(const CameraIntrinsics& camera) : camera_(camera) {}

  // Adds `layout` to `overlay` for the frame at time `now`: on the surface when `surface`
  // holds its pose in this camera (surface_to_visible), else as the corner panel.
  // `presses` and `touches` are the frame's new ones.
  void Add(const WidgetLayout& layout, const SurfaceMapping* surface,
           const std::vector<WidgetPress>& presses, const std::vector<TouchEvent>& touches,
           double now, Overlay* overlay);

  // How the last Add placed the layout, for the HUD.
  bool on_surface() const { return on_surface_; }
  const char* placement() const {
    return on_surface_ ? "widgets on the surface" : "widgets: no surface pose, corner panel";
  }

  // The quad a widget is drawn as on the surface: centre at the widget's centre, lifted
  // onto the mesh (its height under the centre) when the surface has one.
  static OverlayWidget SurfaceQuad(const Widget& widget, const RigidPose& surface_to_camera,
                                   const SurfaceMesh& mesh);

 private:
  struct Recent {
    std::string widget;  // empty for a touch
    double t;
    cv::Point2d surface_mm;
    std::optional<double> height;  // the mesh's z there, once cast
  };
  const std::vector<double>& Heights(const WidgetLayout& layout, const SurfaceMesh& mesh);
  void Remember(const std::vector<WidgetPress>& presses, const std::vector<TouchEvent>& touches,
                double now);
  bool Lit(const std::string& id) const;
  void AddOnSurface(const WidgetLayout& layout, const SurfaceMapping& surface, Overlay* overlay);
  void AddPanel(const WidgetLayout& layout, Overlay* overlay);

  CameraIntrinsics camera_;
  std::vector<Recent> recent_;                                 // presses and touches
  std::vector<std::pair<std::string, double>> slider_values_;  // id, last value
  std::vector<cv::Point2f> outline_;
  std::vector<double> heights_;  // of the widgets of height_layout_ on height_mesh_
  const WidgetLayout* height_layout_ = nullptr;
  const SurfaceMesh* height_mesh_ = nullptr;
  bool on_surface_ = false;
};

}  // namespace handar
