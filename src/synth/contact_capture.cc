#include "synth/contact_capture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "io/thermal_sequence.h"
#include "render/object_views.h"
#include "render/renderer.h"
#include "synth/teapot.h"
#include "synth/thermal_scene.h"
#include "synth/thermal_surface.h"

namespace handar {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kProfileStepMm = 0.25;

double Radians(double deg) { return deg * kPi / 180; }

// Surface rise above the ambient against the distance from a print's centre, sampled
// every kProfileStepMm: a flat sheet of the material touched by a finger pad for
// `dwell_s`, then left for `age_s`.
std::vector<float> PrintProfile(const ThermalMaterial& material, const ContactPrintTruth& print,
                                double ambient_c) {
  const double half = print.radius_mm + 15;
  ThermalSurface surface(material, {2 * half, 2 * half}, 0.5, ambient_c);
  const double e_skin = kSkin.Effusivity();
  constexpr double kChunk = 0.05;
  for (double t = 0; t < print.dwell_s - 1e-9; t += kChunk) {
    const double dt = std::min(kChunk, print.dwell_s - t);
    // Contact conductance in series with the skin's transient resistance sqrt(pi t)/e,
    // as the thermal scene simulator models a touch.
    const double h =
        1.0 / (1.0 / material.contact_conductance + std::sqrt(kPi * (t + dt / 2)) / e_skin);
    surface.Advance(dt, {{{half, half}, print.radius_mm, 1.5, h, print.finger_c}});
  }
  for (double t = 0; t < print.age_s - 1e-9; t += 0.5)
    surface.Advance(std::min(0.5, print.age_s - t), {});
  std::vector<float> profile;
  for (double r = 0; r < half - 1; r += kProfileStepMm)
    profile.push_back(static_cast<float>(surface.TopTemperature({half + r, half}) - ambient_c));
  profile.push_back(0.0f);
  return profile;
}

// World (station) frame: y up, the object's bounding centre at the origin. Camera k
// looks at the origin from its azimuth and elevation.
void StationCamera(double azimuth, double elevation, double distance, Eigen::Matrix3d* r_wc,
                   Eigen::Vector3d* t_wc) {
  const Eigen::Vector3d c(distance * std::cos(elevation) * std::sin(azimuth),
                          distance * std::sin(elevation),
                          distance * std::cos(elevation) * std::cos(azimuth));
  const Eigen::Vector3d z = -c.normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  r_wc->row(0) = x;
  r_wc->row(1) = y;
  r_wc->row(2) = z;
  *t_wc = -(*r_wc) * c;
}

CameraIntrinsics Intrinsics(const ContactCamera& camera) {
  CameraIntrinsics k;
  k.fx = camera.model.fx();
  k.fy = camera.model.fy();
  k.cx = camera.model.cx();
  k.cy = camera.model.cy();
  k.width = camera.model.image_size.width;
  k.height = camera.model.image_size.height;
  return k;
}

struct CameraFrame {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
};

CameraFrame FrameOf(const ContactCamera& camera) {
  cv::Matx33d rotation;
  cv::Rodrigues(camera.rvec, rotation);
  CameraFrame f;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.r(i, j) = rotation(i, j);
  f.t = Eigen::Vector3d(camera.tvec[0], camera.tvec[1], camera.tvec[2]);
  return f;
}

// Cameras seeing `p` (normal `n`) at most `max_angle_deg` obliquely, by their depth buffers.
std::vector<int> SeenBy(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                        const std::vector<ContactCamera>& cameras,
                        const std::vector<cv::Mat>& depths, double max_angle_deg) {
  std::vector<int> seen;
  for (size_t k = 0; k < cameras.size(); ++k) {
    const CameraFrame f = FrameOf(cameras[k]);
    const Eigen::Vector3d q = f.r * p + f.t;
    if (q.z() <= 0) continue;
    const int u = static_cast<int>(
        std::lround(cameras[k].model.fx() * q.x() / q.z() + cameras[k].model.cx()));
    const int v = static_cast<int>(
        std::lround(cameras[k].model.fy() * q.y() / q.z() + cameras[k].model.cy()));
    const cv::Mat& d = depths[k];
    if (u < 0 || v < 0 || u >= d.cols || v >= d.rows) continue;
    if (std::abs(d.at<float>(v, u) - q.z()) > 1.0) continue;
    const Eigen::Vector3d toward_camera = -(f.r.transpose() * q).normalized();
    const double angle = std::acos(std::clamp(std::abs(n.dot(toward_camera)), 0.0, 1.0));
    if (angle <= Radians(max_angle_deg)) seen.push_back(static_cast<int>(k));
  }
  return seen;
}

void PlacePrints(const ContactCaptureSpec& spec, const TriangleMesh& mesh,
                 const std::vector<ContactCamera>& cameras, const std::vector<cv::Mat>& depths,
                 SceneRandom* random, std::vector<ContactPrintTruth>* prints) {
  std::vector<double> cumulative;
  double total = 0;
  for (int t = 0; t < static_cast<int>(mesh.triangles().size()); ++t)
    cumulative.push_back(total += mesh.TriangleArea(t));
  const int count = spec.min_prints +
                    static_cast<int>(random->Next() %
                                     static_cast<uint64_t>(spec.max_prints - spec.min_prints + 1));
  for (int attempt = 0; attempt < 2000 && static_cast<int>(prints->size()) < count; ++attempt) {
    const double pick = random->Uniform(0, total);
    const int t = static_cast<int>(std::lower_bound(cumulative.begin(), cumulative.end(), pick) -
                                   cumulative.begin());
    double a = random->Uniform(), b = random->Uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Eigen::Vector3i& i =
        mesh.triangles()[static_cast<size_t>(std::min<size_t>(t, mesh.triangles().size() - 1))];
    const Eigen::Vector3d v0 = mesh.vertices()[i[0]].cast<double>();
    const Eigen::Vector3d p = v0 + a * (mesh.vertices()[i[1]].cast<double>() - v0) +
                              b * (mesh.vertices()[i[2]].cast<double>() - v0);
    bool apart = true;
    for (const ContactPrintTruth& other : *prints)
      apart = apart && (other.position_mm - p).norm() >= spec.min_separation_mm;
    if (!apart) continue;
    ContactPrintTruth print;
    print.position_mm = p;
    print.normal = mesh.FaceNormal(t);
    print.seen_by = SeenBy(p, print.normal, cameras, depths, spec.max_view_angle_deg);
    if (print.seen_by.empty()) continue;
    print.radius_mm = random->Uniform(spec.min_radius_mm, spec.max_radius_mm);
    print.dwell_s = random->Uniform(spec.min_dwell_s, spec.max_dwell_s);
    print.age_s = random->Uniform(spec.min_age_s, spec.max_age_s);
    print.finger_c = random->Uniform(spec.min_finger_c, spec.max_finger_c);
    prints->push_back(print);
  }
}

// The camera's record of the scene: the surface temperature behind each pixel (from the
// depth buffer), then optics, noise and discretisation as ThermalSceneSimulator does.
void RecordFrames(const ContactCaptureSpec& spec, const ContactCamera& camera, const cv::Mat& depth,
                  const std::vector<ContactPrintTruth>& prints,
                  const std::vector<std::vector<float>>& profiles, double emissivity,
                  SceneRandom* random, std::vector<cv::Mat>* frames) {
  const CameraFrame f = FrameOf(camera);
  const Eigen::Matrix3d r_t = f.r.transpose();
  cv::Mat celsius(depth.size(), CV_32F, cv::Scalar(spec.ambient_c + spec.background_offset_c));
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (z <= 0) continue;
      const Eigen::Vector3d q(z * (u - camera.model.cx()) / camera.model.fx(),
                              z * (v - camera.model.cy()) / camera.model.fy(), z);
      const Eigen::Vector3d p = r_t * (q - f.t);
      double rise = 0;
      for (size_t k = 0; k < prints.size(); ++k) {
        const double s = (p - prints[k].position_mm).norm() / kProfileStepMm;
        const size_t i = static_cast<size_t>(s);
        if (i + 1 >= profiles[k].size()) continue;
        const double w = s - i;
        rise += (1 - w) * profiles[k][i] + w * profiles[k][i + 1];
      }
      // What the camera sees: the surface's emission plus the room it reflects.
      celsius.at<float>(v, u) = static_cast<float>(spec.ambient_c + emissivity * rise);
    }
  cv::Mat blurred;
  if (spec.blur_px > 0)
    cv::GaussianBlur(celsius, blurred, cv::Size(5, 5), spec.blur_px, spec.blur_px,
                     cv::BORDER_REPLICATE);
  else
    blurred = celsius;
  cv::Mat pattern(depth.size(), CV_32F);
  for (int y = 0; y < pattern.rows; ++y)
    for (int x = 0; x < pattern.cols; ++x)
      pattern.at<float>(y, x) = static_cast<float>(random->Normal(0, spec.fixed_pattern_c));
  const double low = spec.ambient_c - 5;
  for (int n = 0; n < spec.frames; ++n) {
    cv::Mat out(depth.size(), CV_16UC1);
    for (int y = 0; y < out.rows; ++y)
      for (int x = 0; x < out.cols; ++x) {
        double c =
            blurred.at<float>(y, x) + pattern.at<float>(y, x) + random->Normal(0, spec.noise_c);
        if (spec.quantize_8bit)
          c = low + std::clamp(std::round((c - low) / 25 * 255), 0.0, 255.0) * 25 / 255;
        out.at<uint16_t>(y, x) =
            static_cast<uint16_t>(std::clamp(std::round(CelsiusToCentikelvin(c)), 1.0, 65534.0));
      }
    frames->push_back(out);
  }
}

Eigen::Vector3d RandomDirection(SceneRandom* random) {
  const double z = random->Uniform(-1, 1), phi = random->Uniform(0, 2 * kPi);
  const double s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// The pose as a calibration and localisation would give it: off by a rotation of
// pose_error_deg about a random axis through the object and a shift of pose_error_mm.
void PerturbPose(const ContactCaptureSpec& spec, SceneRandom* random, ContactCamera* camera) {
  const CameraFrame f = FrameOf(*camera);
  const Eigen::Matrix3d error =
      Eigen::AngleAxisd(Radians(spec.pose_error_deg), RandomDirection(random)).toRotationMatrix();
  const Eigen::Matrix3d r = f.r * error;
  const Eigen::Vector3d t = f.t + spec.pose_error_mm * RandomDirection(random);
  cv::Matx33d rotation;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rotation(i, j) = r(i, j);
  cv::Rodrigues(rotation, camera->rvec);
  camera->tvec = cv::Vec3d(t.x(), t.y(), t.z());
}

}  // namespace

GltfModel MakeContactTeapot() {
  GltfMaterial glaze;
  glaze.name = "glaze";
  glaze.base_color_factor = glm::vec4(0.8f, 0.78f, 0.72f, 1.0f);
  glaze.metallic_factor = 0;
  glaze.roughness_factor = 0.5f;
  glaze.double_sided = true;
  GltfModel model = SingleMeshModel(TessellateTeapot(8, 1000.0 / 30), glaze, "teapot");
  model.path = "teapot (generated, mm)";
  return model;
}

ContactCapture SimulateContactCapture(const ContactCaptureSpec& spec, const GltfModel* model) {
  if (spec.min_prints < 0 || spec.max_prints < spec.min_prints || spec.cameras < 1 ||
      spec.frames < 1)
    throw InputError("contact capture: bad print or camera counts");
  const ThermalMaterial& material = ThermalMaterialByName(spec.material);
  ContactCapture capture;
  capture.spec = spec;
  capture.model = model ? *model : MakeContactTeapot();
  capture.mesh = MeshFromGltf(capture.model);
  SceneRandom random(spec.seed * 0x9E3779B97F4A7C15ull + 17);

  // The object: any turn about its vertical, then a tilt about a random horizontal axis.
  const double yaw = random.Uniform(0, 2 * kPi);
  const double tilt = Radians(random.Uniform(0, spec.max_tilt_deg));
  const double tilt_axis = random.Uniform(0, 2 * kPi);
  const Eigen::Matrix3d r_object =
      (Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(tilt_axis), 0, std::sin(tilt_axis))) *
       Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  const Eigen::Vector3d center = capture.mesh.BoundsCenter();
  const double fx = spec.image_size.width / 2.0 / std::tan(Radians(spec.horizontal_fov_deg) / 2);
  const double azimuth0 = random.Uniform(0, 2 * kPi);
  for (int k = 0; k < spec.cameras; ++k) {
    Eigen::Matrix3d r_wc;
    Eigen::Vector3d t_wc;
    StationCamera(azimuth0 + 2 * kPi * k / spec.cameras +
                      Radians(random.Uniform(-spec.azimuth_jitter_deg, spec.azimuth_jitter_deg)),
                  Radians(random.Uniform(spec.min_elevation_deg, spec.max_elevation_deg)),
                  random.Uniform(spec.min_distance_mm, spec.max_distance_mm), &r_wc, &t_wc);
    // Object to camera: x_c = R_wc (R_o (x - c)) + t_wc.
    const Eigen::Matrix3d r = r_wc * r_object;
    const Eigen::Vector3d t = t_wc - r * center;
    ContactCamera camera;
    camera.model.camera_matrix = cv::Matx33d(fx, 0, (spec.image_size.width - 1) / 2.0, 0, fx,
                                             (spec.image_size.height - 1) / 2.0, 0, 0, 1);
    camera.model.image_size = spec.image_size;
    cv::Matx33d rotation;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rotation(i, j) = r(i, j);
    cv::Rodrigues(rotation, camera.rvec);
    camera.tvec = cv::Vec3d(t.x(), t.y(), t.z());
    capture.cameras.push_back(camera);
  }

  const Eigen::Vector3d c = capture.mesh.BoundsCenter();
  ObjectViewRenderer views(capture.model, cv::Vec3d(c.x(), c.y(), c.z()),
                           capture.mesh.BoundsRadius());
  std::vector<cv::Mat> depths(capture.cameras.size());
  for (size_t k = 0; k < capture.cameras.size(); ++k)
    views.Depth(Intrinsics(capture.cameras[k]),
                PoseMatrix(capture.cameras[k].rvec, capture.cameras[k].tvec), &depths[k]);

  PlacePrints(spec, capture.mesh, capture.cameras, depths, &random, &capture.prints);
  std::vector<std::vector<float>> profiles;
  for (ContactPrintTruth& print : capture.prints) {
    profiles.push_back(PrintProfile(material, print, spec.ambient_c));
    print.peak_rise_c = profiles.back()[0];
  }
  for (size_t k = 0; k < capture.cameras.size(); ++k) {
    capture.frames.emplace_back();
    RecordFrames(spec, capture.cameras[k], depths[k], capture.prints, profiles, material.emissivity,
                 &random, &capture.frames.back());
  }
  for (ContactCamera& camera : capture.cameras) PerturbPose(spec, &random, &camera);
  return capture;
}

void ContactScore::Add(const ContactScore& other) {
  true_positives += other.true_positives;
  false_positives += other.false_positives;
  false_negatives += other.false_negatives;
  errors_mm.insert(errors_mm.end(), other.errors_mm.begin(), other.errors_mm.end());
}

double ContactScore::Precision() const {
  const int detected = true_positives + false_positives;
  return detected ? static_cast<double>(true_positives) / detected : 1.0;
}

double ContactScore::Recall() const {
  const int truth = true_positives + false_negatives;
  return truth ? static_cast<double>(true_positives) / truth : 1.0;
}

double ContactScore::MedianErrorMm() const {
  if (errors_mm.empty()) return 0;
  std::vector<double> sorted = errors_mm;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  return n % 2 ? sorted[n / 2] : (sorted[n / 2 - 1] + sorted[n / 2]) / 2;
}

ContactScore ScoreContacts(const std::vector<ContactPrintTruth>& prints,
                           const std::vector<Contact>& contacts, double match_mm) {
  struct Pair {
    double distance;
    size_t print, contact;
  };
  std::vector<Pair> pairs;
  for (size_t p = 0; p < prints.size(); ++p)
    for (size_t c = 0; c < contacts.size(); ++c) {
      const double d = (prints[p].position_mm - contacts[c].best.position_mm).norm();
      if (d <= match_mm) pairs.push_back({d, p, c});
    }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
  std::vector<bool> print_used(prints.size()), contact_used(contacts.size());
  ContactScore score;
  for (const Pair& pair : pairs) {
    if (print_used[pair.print] || contact_used[pair.contact]) continue;
    print_used[pair.print] = contact_used[pair.contact] = true;
    ++score.true_positives;
    score.errors_mm.push_back(pair.distance);
  }
  score.false_positives = static_cast<int>(contacts.size()) - score.true_positives;
  score.false_negatives = static_cast<int>(prints.size()) - score.true_positives;
  return score;
}

}  // namespace handar
