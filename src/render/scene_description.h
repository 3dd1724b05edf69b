// A scene described in data (render_snapshots/scenes.json): camera intrinsics, a
// background photo, light, models with OpenCV poses and joint overrides, overlays.
// SceneRenderer draws one with a Renderer, loading each model file once.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/overlay.h"
#include "render/renderer.h"

namespace handar {

struct JointRotation {
  std::string joint;
  cv::Vec3d rotation_deg;  // XYZ Euler angles in the joint's frame
};

struct JointChain {
  std::vector<std::string> joints;
  cv::Vec3d axis{1, 0, 0};
  std::vector<double> angles_deg;
};

struct SceneModel {
  std::string file;  // relative to the data root
  cv::Vec3d rvec, tvec;
  double scale = 1.0;
  std::vector<JointRotation> joints;
  std::vector<JointChain> chains;
  int animation = -1;
  double animation_time = 0;
  // Part of the camera frame (a hand seen by the camera): drawn into the background first,
  // its depth then hiding the other models where it is nearer (Renderer::SetOccluder).
  bool in_frame = false;
  double shadow = 0;  // contact shadow strength under the model (0: none)
};

struct SceneDescription {
  std::string name;
  CameraIntrinsics camera;
  double near = 0.02, far = 20;
  std::string background;  // relative to the data root; empty: black
  LightParams light;
  std::vector<SceneModel> models;
  Overlay overlay;
  double min_psnr_db = 0, max_pixel_error = 0;  // tolerances (0: use the file's defaults)
  int msaa = 0;  // > 0: drawn by SceneRenderer's multisampled renderer (4x in the regression)
};

// Parses the "scenes" array of a scenes file; `where` names the file in errors
// (InputError "<where>: scenes[i].key ...").
std::vector<SceneDescription> ParseScenes(const nlohmann::json& scenes, const std::string& where);

class SceneRenderer {
 public:
  // `multisampled` draws the scenes with msaa (a renderer of the same context made with
  // that many samples); null: such scenes are an InputError.
  explicit SceneRenderer(Renderer* renderer, Renderer* multisampled = nullptr)
      : renderer_(renderer), multisampled_(multisampled) {}

  // Draws `scene` (resizing the context to its camera) and reads the frame back.
  // Unsupported features of its models are added to `unsupported` once per model file.
  void Render(const SceneDescription& scene, cv::Mat* bgr,
              std::vector<std::string>* unsupported = nullptr);

 private:
  struct LoadedModel {
    std::unique_ptr<GltfModel> model;
    std::shared_ptr<GpuModel> gpu;
  };
  const LoadedModel& Load(const std::string& file, std::vector<std::string>* unsupported);

  Renderer* renderer_;
  Renderer* multisampled_;
  cv::Mat frame_, depth_, coverage_;  // the camera frame of in_frame models
  std::map<std::string, LoadedModel> models_;
  std::map<std::string, cv::Mat> backgrounds_;
};

}  // namespace handar
