// One frame of AR: the camera frame as background, glTF models posed in the camera's
// frame and composited over it with depth, then widgets and image-space overlays. The
// same calls draw into an OSMesa buffer or a GLFW window (render_context.h); no GL
// type appears here. Lighting: a key directional light plus a sky/ground hemisphere on
// metallic-roughness materials (shaders/pbr.frag).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/gltf_model.h"
#include "render/model_pose.h"
#include "render/overlay.h"
#include "render/render_context.h"

namespace handar {

struct LightParams {
  // Direction from the scene toward the light in the OpenCV camera frame (x right,
  // y down, z forward): by default above, left of and in front of the object.
  cv::Vec3d toward_light{-0.4, -0.8, -0.45};
  cv::Vec3d color{1.0, 0.97, 0.92};
  double intensity = 3.0;
  cv::Vec3d sky{0.55, 0.6, 0.7}, ground{0.3, 0.27, 0.24};
  double ambient = 1.0;
  double exposure = 1.0;
};

class GpuModel;  // a model's GL copy, made by Renderer::Upload

struct RendererOptions {
  std::string shader_dir;  // empty: shaders/ under the data root
  // Samples per pixel of multisampled anti-aliasing: 0 or 1 draw straight into the
  // context's framebuffer; 2 and more draw into a multisampled framebuffer object that
  // EndFrame resolves into it (either backend). Above the driver's limit: the limit.
  int msaa_samples = 0;
};

class Renderer {
 public:
  using Options = RendererOptions;
  // Makes `context` current and builds the shader programs; `context` must outlive
  // the renderer. A missing or broken shader file is an InputError naming it.
  explicit Renderer(RenderContext* context, const Options& options = Options());
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  void SetCamera(const CameraIntrinsics& camera, double near, double far);
  void SetLight(const LightParams& light);

  // The GPU copy of `model`, which must outlive it.
  std::shared_ptr<GpuModel> Upload(const GltfModel& model);

  // Clears the frame and draws `background` (BGR8, stretched to the framebuffer; empty
  // for a black background).
  void BeginFrame(const cv::Mat& background);
  // Queues `model` in `pose`, placed by `model_to_camera` (model units to the OpenCV
  // camera frame). Opaque and masked primitives are drawn first, then blended ones
  // from back to front, at EndFrame. `opacity` below 1 blends the whole model over what is
  // behind it (a model fading out).
  void DrawModel(const GpuModel& model, const ModelPose& pose, const cv::Matx44d& model_to_camera,
                 float opacity = 1.0f);
  // Queues a soft contact shadow of `model` on the plane of its base (its lowest y, glTF
  // up; render/contact_shadow.h), `strength` 0-1 its darkness, drawn under the models;
  // nothing when the camera is below that plane.
  void DrawContactShadow(const GpuModel& model, const ModelPose& pose,
                         const cv::Matx44d& model_to_camera, float strength);
  // What the camera frame shows in front of the models, for this frame (after
  // BeginFrame): per pixel its distance along the optical axis in the units of
  // SetCamera's clip planes (CV_32F, 0: nothing) and its coverage (CV_8U, 255 opaque,
  // less at soft edges), both of the framebuffer's size. Where a covered pixel is nearer
  // than the model or shadow drawn there, the background frame shows again, blended by
  // the coverage. Widgets and image overlays are not occluded.
  void SetOccluder(const cv::Mat& depth, const cv::Mat& coverage);
  // Queues widgets (with depth) and image-space overlays (on top) of `overlay`.
  void DrawOverlay(const Overlay& overlay);
  // Draws what was queued; the frame can then be read or presented.
  void EndFrame();

  // The frame after EndFrame: colour (BGR8) and distance along the optical axis
  // (CV_32F, 0 where only background was drawn).
  void ReadColor(cv::Mat* bgr);
  void ReadDepth(cv::Mat* metric_depth);

  RenderContext& context() { return *context_; }
  // Samples per pixel in use (0: no multisampling).
  int msaa_samples() const;

 private:
  struct Impl;
  RenderContext* context_;
  std::unique_ptr<Impl> impl_;
};

// model_to_camera of an OpenCV rvec/tvec with a uniform model scale.
cv::Matx44d PoseMatrix(const cv::Vec3d& rvec, const cv::Vec3d& tvec, double scale = 1.0);

}  // namespace handar
