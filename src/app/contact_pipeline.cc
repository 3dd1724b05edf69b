#include "app/contact_pipeline.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "io/thermal_sequence.h"
#include "render/object_views.h"
#include "render/renderer.h"
#include "vision/file_storage.h"

namespace handar {
namespace fs = std::filesystem;
namespace {

CameraIntrinsics PinholeOf(const CameraModel& model) {
  CameraIntrinsics k;
  k.fx = model.fx();
  k.fy = model.fy();
  k.cx = model.cx();
  k.cy = model.cy();
  k.width = model.image_size.width;
  k.height = model.image_size.height;
  return k;
}

cv::Vec3d ReadVector(const cv::FileStorage& file, const char* key, const std::string& path) {
  if (file[key].empty())
    throw InputError(path + ": camera file has no '" + key + "' (object pose)");
  const cv::Mat m = ReadSmallMatrix(file.root(), key, path);
  if (m.total() != 3) throw InputError(path + ": '" + key + "' must be a 3x1 OpenCV matrix");
  return cv::Vec3d(m.ptr<double>()[0], m.ptr<double>()[1], m.ptr<double>()[2]);
}

cv::Mat CentikelvinToCelsius(const cv::Mat& ck) {
  cv::Mat celsius;
  ck.convertTo(celsius, CV_32F, 0.01, -273.15);
  return celsius;
}

// A colour per contact index, distinct for neighbours (BGR).
cv::Scalar ContactColor(size_t i) {
  static const cv::Scalar kPalette[] = {{40, 40, 230},  {40, 200, 40},  {230, 120, 30},
                                        {30, 200, 230}, {200, 40, 200}, {230, 230, 40},
                                        {0, 120, 255},  {160, 80, 0}};
  return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

}  // namespace

ContactCamera ReadContactCamera(const std::string& path) {
  ContactCamera camera;
  camera.model = ReadCameraModel(path);
  cv::FileStorage file;
  OpenFileStorage(path, "camera file", &file);
  camera.rvec = ReadVector(file, "rvec", path);
  camera.tvec = ReadVector(file, "tvec", path);
  return camera;
}

std::string ContactCameraYaml(const ContactCamera& camera) {
  cv::FileStorage file(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  file << "image_width" << camera.model.image_size.width;
  file << "image_height" << camera.model.image_size.height;
  file << "camera_matrix" << cv::Mat(camera.model.camera_matrix);
  file << "distortion_coefficients" << camera.model.distortion;
  file << "avg_reprojection_error" << camera.model.avg_reprojection_error;
  file << "rvec" << cv::Mat(camera.rvec);
  file << "tvec" << cv::Mat(camera.tvec);
  return file.releaseAndGetString();
}

cv::Mat ReadThermalView(const std::string& path) {
  if (!fs::exists(path)) throw InputError(path + ": no such thermal image or folder");
  if (!fs::is_directory(path)) {
    const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (image.empty()) throw InputError(path + ": not an image");
    if (image.type() != CV_16UC1)
      throw InputError(path + ": not a 16-bit grey thermal image (centikelvin)");
    return CentikelvinToCelsius(image);
  }
  ThermalSequenceSource source(path);
  cv::Mat sum;
  int frames = 0;
  Frame frame;
  while (source.Read(frame)) {
    if (sum.empty()) sum = cv::Mat::zeros(frame.image.size(), CV_64F);
    cv::accumulate(frame.image, sum);
    ++frames;
  }
  if (frames == 0) throw InputError(path + ": no usable thermal frame");
  cv::Mat celsius;
  sum.convertTo(celsius, CV_32F, 0.01 / frames, -273.15);
  return celsius;
}

ContactPipeline::ContactPipeline(const GltfModel& model, const WarmRegionParams& regions,
                                 const ContactParams& contacts)
    : model_(model), mesh_(MeshFromGltf(model)), detector_(regions), mapper_(contacts, &mesh_) {
  const Eigen::Vector3d c = mesh_.BoundsCenter();
  renderer_ = std::make_unique<ObjectViewRenderer>(model_, cv::Vec3d(c.x(), c.y(), c.z()),
                                                   mesh_.BoundsRadius());
}

ContactPipeline::~ContactPipeline() = default;

ContactMapResult ContactPipeline::Run(const std::vector<ContactView>& views) {
  ContactMapResult result;
  std::vector<ContactCandidate> candidates;
  for (size_t k = 0; k < views.size(); ++k) {
    const ContactView& view = views[k];
    CheckFrameSize(view.camera.model, view.celsius.size(), view.name);
    renderer_->Depth(PinholeOf(view.camera.model), PoseMatrix(view.camera.rvec, view.camera.tvec),
                     &depth_);
    cv::compare(depth_, 0, mask_, cv::CMP_GT);
    if (cv::countNonZero(mask_) == 0)
      throw InputError(view.name +
                       ": the camera sees nothing of the object (no mesh pixel in "
                       "its image; check rvec/tvec and the mesh's units, mm)");
    ContactViewReport report;
    report.name = view.name;
    detector_.Process(view.celsius, mask_, &regions_, &report.object_c);
    report.regions = static_cast<int>(regions_.size());
    const size_t before = candidates.size();
    mapper_.Map(static_cast<int>(k), view.camera, depth_, regions_, &candidates, &report.rejected);
    report.mapped = static_cast<int>(candidates.size() - before);
    result.views.push_back(report);
  }
  result.contacts = mapper_.Fuse(candidates);
  return result;
}

cv::Mat ContactPipeline::Overlay(const std::vector<ContactView>& views,
                                 const std::vector<Contact>& contacts) {
  std::vector<cv::Mat> tiles;
  for (size_t k = 0; k < views.size(); ++k) {
    const ContactCamera& camera = views[k].camera;
    const CameraIntrinsics pinhole = PinholeOf(camera.model);
    const cv::Matx44d pose = PoseMatrix(camera.rvec, camera.tvec);
    renderer_->Depth(pinhole, pose, &depth_);
    handar::Overlay overlay;
    for (size_t i = 0; i < contacts.size(); ++i) {
      const Eigen::Vector3d& p = contacts[i].best.position_mm;
      const cv::Vec4d q = pose * cv::Vec4d(p.x(), p.y(), p.z(), 1.0);
      if (q[2] <= 0) continue;
      const cv::Point2f px(static_cast<float>(pinhole.fx * q[0] / q[2] + pinhole.cx),
                           static_cast<float>(pinhole.fy * q[1] / q[2] + pinhole.cy));
      const int u = static_cast<int>(std::lround(px.x)), v = static_cast<int>(std::lround(px.y));
      if (u < 0 || v < 0 || u >= depth_.cols || v >= depth_.rows) continue;
      if (std::abs(depth_.at<float>(v, u) - q[2]) > 3.0) continue;  // hidden from here
      const float radius =
          std::max(2.0f, static_cast<float>(contacts[i].best.radius_mm * pinhole.fx / q[2]));
      if (contacts[i].best.camera == static_cast<int>(k))
        overlay.AddPoint(px, radius + 1.5f, cv::Scalar(255, 255, 255));
      overlay.AddPoint(px, radius, ContactColor(i));
    }
    overlay.AddText({6, 16}, fs::path(views[k].name).filename().string(), 14,
                    cv::Scalar(255, 255, 255));
    cv::Mat tile;
    renderer_->Shaded(pinhole, pose, cv::Mat(), overlay, &tile);
    tiles.push_back(tile);
  }
  // Side by side at the height of the tallest view.
  int height = 0;
  for (const cv::Mat& t : tiles) height = std::max(height, t.rows);
  for (cv::Mat& t : tiles)
    if (t.rows < height)
      cv::copyMakeBorder(t, t, 0, height - t.rows, 0, 0, cv::BORDER_CONSTANT, cv::Scalar());
  cv::Mat mosaic;
  cv::hconcat(tiles, mosaic);
  return mosaic;
}

nlohmann::ordered_json ContactsJson(const ContactMapResult& result) {
  const auto round = [](double v, double step) { return std::round(v / step) * step; };
  const auto vec = [&](const Eigen::Vector3d& v, double step) {
    return nlohmann::ordered_json::array(
        {round(v.x(), step), round(v.y(), step), round(v.z(), step)});
  };
  nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
  for (size_t i = 0; i < result.contacts.size(); ++i) {
    const Contact& c = result.contacts[i];
    contacts.push_back({{"id", i},
                        {"position_mm", vec(c.best.position_mm, 0.01)},
                        {"radius_mm", round(c.best.radius_mm, 0.01)},
                        {"normal", vec(c.best.normal, 0.0001)},
                        {"camera", c.best.camera},
                        {"pixel", {round(c.best.pixel.x, 0.01), round(c.best.pixel.y, 0.01)}},
                        {"incidence_deg", round(c.best.axis_angle_deg, 0.01)},
                        {"contrast_c", round(c.best.peak_c, 0.001)},
                        {"cameras", c.cameras}});
  }
  nlohmann::ordered_json views = nlohmann::ordered_json::array();
  for (const ContactViewReport& v : result.views)
    views.push_back({{"camera", v.name},
                     {"object_c", round(v.object_c, 0.001)},
                     {"regions", v.regions},
                     {"mapped", v.mapped},
                     {"rejected",
                      {{"outside_object", v.rejected.outside_object},
                       {"occluded", v.rejected.occluded},
                       {"grazing", v.rejected.grazing},
                       {"size", v.rejected.size}}}});
  return {{"contacts", contacts}, {"views", views}};
}

}  // namespace handar
