// What the AR application draws for one frame, the same in a window and off-screen: the
// camera frame (optionally with the skin mask tinted in), the current model standing on
// the marker hand with the hand mouse's transform, the widgets (on the located surface,
// else a corner panel; app/widget_view.h) with recent presses lit, debug overlays
// (contours, fingertips with their finger names, axes) and the HUD. The hands hide the
// model where they are nearer to the camera (app/hand_occluder.h), the model casts a
// contact shadow on the palm, and edges are multisampled when asked (config sections
// "render" and "occlusion").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/ar_pipeline.h"
#include "app/hand_occluder.h"
#include "app/render_params.h"
#include "app/widget_view.h"
#include "render/renderer.h"

namespace handar {

struct ViewOptions {
  bool mask = false, contour = false, fingertips = true, axes = true, hud = true;
};

// The HUD's figures, measured by the caller (the view reads no clock).
struct HudFigures {
  double fps = 0, processing_ms = 0, latency_ms = 0;
  std::string note;       // e.g. the last action of a key
  std::string recording;  // the live recording's status (app/live_recording)
};

// Model units → hand frame (mm): the model's +y (glTF up) along the palm normal, its base
// on the palm centre, its largest side `size_mm` long.
cv::Matx44d ModelOnPalm(const GltfModel& model, double size_mm);

class ArView {
 public:
  // models: glTF files (at least one), switched with NextModel.
  ArView(RenderContext* context, const CameraModel& camera, const std::vector<std::string>& models,
         double model_size_mm, const RenderParams& render = RenderParams(),
         const HandOccluderParams& occlusion = HandOccluderParams());

  // Draws the frame into the context (not presented).
  void Draw(const cv::Mat& frame, const ArPipeline& pipeline, const ViewOptions& options,
            const HudFigures& hud);
  void ReadColor(cv::Mat* bgr) { renderer_.ReadColor(bgr); }
  void NextModel() { current_ = (current_ + 1) % models_.size(); }
  const std::string& model_name() const { return models_[current_].name; }

 private:
  struct LoadedModel {
    std::string name;
    std::unique_ptr<GltfModel> gltf;  // GpuModel and ModelPose refer to it: a stable address
    std::shared_ptr<GpuModel> gpu;
    std::unique_ptr<ModelPose> pose;
    cv::Matx44d on_palm;
  };
  void AddHandOverlays(const ArPipeline& pipeline, const ViewOptions& options);
  void AddHud(const ArPipeline& pipeline, const HudFigures& hud);

  Renderer renderer_;
  CameraModel camera_;
  CameraIntrinsics intrinsics_;
  RenderParams render_;
  HandOccluder occluder_;
  std::vector<LoadedModel> models_;
  size_t current_ = 0;
  Overlay overlay_;
  cv::Mat tinted_, mask_full_;
  std::vector<cv::Point2f> outline_;
  WidgetView widget_view_;
  char text_[160];
  std::string hud_line_;  // a HUD line, reused frame to frame
};

}  // namespace handar
