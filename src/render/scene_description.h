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
};

// Parses the "scenes" array of a scenes file; `where` names the file in errors
// (InputError "<where>: scenes[i].key ...").
std::vector<SceneDescription> ParseScenes(const nlohmann::json& scenes, const std::string& where);

class SceneRenderer {
 public:
  explicit SceneRenderer(Renderer* renderer) : renderer_(renderer) {}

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
  std::map<std::string, LoadedModel> models_;
  std::map<std::string, cv::Mat> backgrounds_;
};

}  // namespace handar
