// `handar contacts` without the command line: the camera files (intrinsics + pose), the
// thermal views, and the wiring of the contact stages (per camera: depth buffer of the
// mesh, warm regions, mapping onto the mesh; then fusion over the cameras) plus the
// overlay image. Shared by the command, the evaluation and the tests.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "app/config.h"
#include "contacts/contact_mapper.h"
#include "contacts/triangle_mesh.h"
#include "contacts/warm_regions.h"
#include "render/gltf_model.h"

namespace handar {

class ObjectViewRenderer;

// A camera file: OpenCV FileStorage YAML with the calibration keys of calibrate-camera
// (camera_matrix, distortion_coefficients, image_width, image_height) plus `rvec` and
// `tvec` (3x1), the pose mapping object millimetres to the camera. InputError naming
// the file when anything is missing or malformed.
ContactCamera ReadContactCamera(const std::string& path);
std::string ContactCameraYaml(const ContactCamera& camera);

// A thermal view: a folder in the thermal sequence format (its frames averaged) or one
// 16-bit PNG, as degrees Celsius (CV_32F). InputError when unreadable.
cv::Mat ReadThermalView(const std::string& path);

struct ContactView {
  std::string name;  // for messages: the camera file
  ContactCamera camera;
  cv::Mat celsius;  // CV_32F, the calibrated size
};

struct ContactViewReport {
  std::string name;
  double object_c = 0;
  int regions = 0, mapped = 0;
  MappingRejections rejected;
};

struct ContactMapResult {
  std::vector<Contact> contacts;
  std::vector<ContactViewReport> views;
};

class ContactPipeline {
 public:
  // `model` (mm) must outlive the pipeline. InputError for a mesh without triangles.
  ContactPipeline(const GltfModel& model, const WarmRegionParams& regions,
                  const ContactParams& contacts);
  ~ContactPipeline();

  // InputError when a view's image size differs from its calibration or a camera sees
  // nothing of the object.
  ContactMapResult Run(const std::vector<ContactView>& views);
  // Each camera's view of the shaded model with the contacts it sees as coloured discs
  // (the camera that gave a contact outlined in white), the views side by side.
  cv::Mat Overlay(const std::vector<ContactView>& views, const std::vector<Contact>& contacts);

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  const GltfModel& model_;
  TriangleMesh mesh_;
  WarmRegionDetector detector_;
  ContactMapper mapper_;
  std::unique_ptr<ObjectViewRenderer> renderer_;
  cv::Mat depth_, mask_;
  std::vector<WarmRegion> regions_;
};

nlohmann::ordered_json ContactsJson(const ContactMapResult& result);

}  // namespace handar
