// One object seen by several calibrated cameras, each rendered off-screen in turn: its
// depth buffer (distance along the optical axis per pixel, the z-buffer 002 uses for
// visibility) and a shaded view with overlays. The clip planes are fitted to the
// object's bounding sphere from each camera, which keeps the depth precise.
#pragma once

#include <memory>
#include <opencv2/core.hpp>

#include "render/camera.h"
#include "render/gltf_model.h"
#include "render/overlay.h"

namespace handar {

class Renderer;
class RenderContext;
class GpuModel;
class ModelPose;

class ObjectViewRenderer {
 public:
  // `model` must outlive the renderer; bounds_center / bounds_radius: a sphere in model
  // units holding the whole model.
  ObjectViewRenderer(const GltfModel& model, const cv::Vec3d& bounds_center, double bounds_radius);
  ~ObjectViewRenderer();

  // Metric depth (CV_32F, 0 where the object is not seen) of the model placed by
  // `model_to_camera` (model units to the OpenCV camera frame).
  void Depth(const CameraIntrinsics& camera, const cv::Matx44d& model_to_camera, cv::Mat* depth);
  // The shaded model over `background` (BGR8 of the camera's size, or empty for black)
  // with `overlay` on top, BGR8.
  void Shaded(const CameraIntrinsics& camera, const cv::Matx44d& model_to_camera,
              const cv::Mat& background, const Overlay& overlay, cv::Mat* bgr);

 private:
  void Draw(const CameraIntrinsics& camera, const cv::Matx44d& model_to_camera,
            const cv::Mat& background, const Overlay* overlay);

  const GltfModel& model_;
  cv::Vec3d bounds_center_;
  double bounds_radius_;
  std::unique_ptr<RenderContext> context_;
  std::unique_ptr<Renderer> renderer_;
  std::shared_ptr<GpuModel> gpu_;
  std::unique_ptr<ModelPose> pose_;
};

}  // namespace handar
