#include "render/object_views.h"

#include <algorithm>

#include "core/errors.h"
#include "render/model_pose.h"
#include "render/render_context.h"
#include "render/renderer.h"

namespace handar {

ObjectViewRenderer::ObjectViewRenderer(const GltfModel& model, const cv::Vec3d& bounds_center,
                                       double bounds_radius)
    : model_(model), bounds_center_(bounds_center), bounds_radius_(bounds_radius) {
  context_ = CreateOsmesaContext({64, 64});
  renderer_ = std::make_unique<Renderer>(context_.get());
  gpu_ = renderer_->Upload(model_);
  pose_ = std::make_unique<ModelPose>(model_);
}

ObjectViewRenderer::~ObjectViewRenderer() = default;

void ObjectViewRenderer::Draw(const CameraIntrinsics& camera, const cv::Matx44d& model_to_camera,
                              const cv::Mat& background, const Overlay* overlay) {
  const cv::Size size(camera.width, camera.height);
  CheckRenderSize(size, 8192);
  if (context_->size() != size) context_->Resize(size);
  // Clip planes around the bounding sphere as this camera sees it.
  const cv::Vec4d c =
      model_to_camera * cv::Vec4d(bounds_center_[0], bounds_center_[1], bounds_center_[2], 1.0);
  const double margin = 1.05 * bounds_radius_ + 1e-3;
  const double far = std::max(c[2] + margin, 1e-2);
  const double near = std::max(c[2] - margin, far * 1e-4);
  renderer_->SetCamera(camera, near, far);
  renderer_->BeginFrame(background);
  renderer_->DrawModel(*gpu_, *pose_, model_to_camera);
  if (overlay) renderer_->DrawOverlay(*overlay);
  renderer_->EndFrame();
}

void ObjectViewRenderer::Depth(const CameraIntrinsics& camera, const cv::Matx44d& model_to_camera,
                               cv::Mat* depth) {
  Draw(camera, model_to_camera, cv::Mat(), nullptr);
  renderer_->ReadDepth(depth);
}

void ObjectViewRenderer::Shaded(const CameraIntrinsics& camera, const cv::Matx44d& model_to_camera,
                                const cv::Mat& background, const Overlay& overlay, cv::Mat* bgr) {
  Draw(camera, model_to_camera, background, &overlay);
  renderer_->ReadColor(bgr);
}

}  // namespace handar
