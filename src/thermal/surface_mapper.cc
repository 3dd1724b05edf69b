#include "thermal/surface_mapper.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/calib3d.hpp>

#include "core/errors.h"
#include "vision/file_storage.h"

namespace handar {

RigidPose RigidPose::FromRvecTvec(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  RigidPose pose;
  cv::Rodrigues(rvec, pose.rotation);
  pose.translation = tvec;
  return pose;
}

cv::Vec3d RigidPose::Rvec() const {
  cv::Vec3d rvec;
  cv::Rodrigues(rotation, rvec);
  return rvec;
}

RigidPose RigidPose::Inverse() const {
  RigidPose inverse;
  inverse.rotation = rotation.t();
  inverse.translation = -(inverse.rotation * translation);
  return inverse;
}

RigidPose RigidPose::Compose(const RigidPose& inner) const {
  RigidPose out;
  out.rotation = rotation * inner.rotation;
  out.translation = rotation * inner.translation + translation;
  return out;
}

SurfaceMesh PlaneMesh(const cv::Rect2d& rect_mm) {
  const double x0 = rect_mm.x, y0 = rect_mm.y;
  const double x1 = x0 + rect_mm.width, y1 = y0 + rect_mm.height;
  return {{{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}}, {{0, 1, 2}, {0, 2, 3}}};
}

std::optional<SurfaceHit> IntersectRay(const SurfaceMesh& mesh, const cv::Vec3d& origin,
                                       const cv::Vec3d& direction) {
  constexpr double kParallel = 1e-12;
  std::optional<SurfaceHit> nearest;
  const double length = cv::norm(direction);
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const cv::Vec3d& a = mesh.vertices[mesh.triangles[i][0]];
    const cv::Vec3d edge1 = mesh.vertices[mesh.triangles[i][1]] - a;
    const cv::Vec3d edge2 = mesh.vertices[mesh.triangles[i][2]] - a;
    const cv::Vec3d p = direction.cross(edge2);
    const double det = edge1.dot(p);
    if (std::abs(det) < kParallel) continue;
    const cv::Vec3d to_origin = origin - a;
    const double u = to_origin.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const cv::Vec3d q = to_origin.cross(edge1);
    const double v = direction.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double s = edge2.dot(q) / det;
    if (s <= 0) continue;
    if (!nearest || s * length < nearest->distance_mm)
      nearest = SurfaceHit{origin + s * direction, s * length, static_cast<int>(i)};
  }
  return nearest;
}

SurfaceMapper::SurfaceMapper(const CameraModel& thermal, SurfaceMesh mesh)
    : thermal_(thermal), mesh_(std::move(mesh)) {}

std::optional<SurfaceHit> SurfaceMapper::MapPixel(const cv::Point2d& thermal_px) const {
  std::vector<cv::Point2d> pixel{thermal_px}, normalized;
  cv::undistortPoints(pixel, normalized, thermal_.camera_matrix, thermal_.distortion);
  const RigidPose thermal_to_surface = surface_to_thermal_.Inverse();
  const cv::Vec3d ray_camera(normalized[0].x, normalized[0].y, 1.0);
  return IntersectRay(mesh_, thermal_to_surface.translation,
                      thermal_to_surface.rotation * ray_camera);
}

cv::Point2d SurfaceMapper::ProjectToThermal(const cv::Vec3d& surface_mm) const {
  std::vector<cv::Point3d> point{cv::Point3d(surface_mm)};
  std::vector<cv::Point2d> pixel;
  cv::projectPoints(point, surface_to_thermal_.Rvec(), surface_to_thermal_.translation,
                    thermal_.camera_matrix, thermal_.distortion, pixel);
  return pixel[0];
}

std::optional<cv::Matx23d> SurfaceMapper::LocalImageToSurface(const cv::Point2d& thermal_px) const {
  const auto centre = MapPixel(thermal_px);
  const auto right = MapPixel(thermal_px + cv::Point2d(1, 0));
  const auto down = MapPixel(thermal_px + cv::Point2d(0, 1));
  if (!centre || !right || !down) return std::nullopt;
  const cv::Vec3d dx = right->point_mm - centre->point_mm;
  const cv::Vec3d dy = down->point_mm - centre->point_mm;
  const cv::Vec3d& c = centre->point_mm;
  return cv::Matx23d(dx[0], dy[0], c[0] - dx[0] * thermal_px.x - dy[0] * thermal_px.y,  //
                     dx[1], dy[1], c[1] - dx[1] * thermal_px.x - dy[1] * thermal_px.y);
}

SurfaceMapper SurfaceMapping::Mapper() const {
  SurfaceMapper mapper(thermal, mesh.triangles.empty() ? PlaneMesh(plane_mm) : mesh);
  mapper.SetSurfacePose(surface_to_thermal);
  return mapper;
}

namespace {

// A pose stored as two 3-vectors (rvec, tvec); InputError naming the file when either is
// missing, not a small matrix of 3 finite values.
RigidPose ReadPose(const cv::FileNode& map, const char* rvec_key, const char* tvec_key,
                   const std::string& path) {
  const cv::Mat rvec = ReadSmallMatrix(map, rvec_key, path);
  const cv::Mat tvec = ReadSmallMatrix(map, tvec_key, path);
  if (rvec.total() != 3 || tvec.total() != 3)
    throw InputError(path + ": needs '" + rvec_key + "' and '" + tvec_key + "' (3 values each)");
  return RigidPose::FromRvecTvec(cv::Vec3d(rvec.reshape(1, 3)), cv::Vec3d(tvec.reshape(1, 3)));
}

}  // namespace

std::string SurfaceMappingYaml(const SurfaceMapping& mapping) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "thermal"
     << "{";
  WriteCameraModel(mapping.thermal, &fs);
  fs << "}";
  fs << "surface_rvec" << cv::Mat(mapping.surface_to_thermal.Rvec());
  fs << "surface_tvec" << cv::Mat(mapping.surface_to_thermal.translation);
  const cv::Rect2d& p = mapping.plane_mm;
  fs << "plane_mm" << std::vector<double>{p.x, p.y, p.width, p.height};
  fs << "markers" << mapping.markers;
  fs << "reproj_px" << mapping.reproj_px;
  if (mapping.surface_to_visible) {
    fs << "visible_rvec" << cv::Mat(mapping.surface_to_visible->Rvec());
    fs << "visible_tvec" << cv::Mat(mapping.surface_to_visible->translation);
  }
  if (!mapping.mesh_file.empty()) fs << "mesh" << mapping.mesh_file;
  return fs.releaseAndGetString();
}

SurfaceMapping ReadSurfaceMapping(const std::string& path) {
  cv::FileStorage fs;
  OpenFileStorage(path, "surface file", &fs);
  if (!fs["thermal"].isMap()) throw InputError(path + ": no 'thermal' camera map");
  SurfaceMapping mapping;
  mapping.thermal = ReadCameraModel(fs["thermal"], path + " (thermal)");
  mapping.surface_to_thermal = ReadPose(fs.root(), "surface_rvec", "surface_tvec", path);
  std::vector<double> plane;
  try {
    fs["plane_mm"] >> plane;
  } catch (const cv::Exception&) {
  }
  if (plane.size() != 4 || !std::isfinite(plane[0]) || !std::isfinite(plane[1]) ||
      !(plane[2] > 0 && plane[3] > 0 && std::isfinite(plane[2]) && std::isfinite(plane[3])))
    throw InputError(path + ": 'plane_mm' must be [x, y, width, height] with a positive size");
  mapping.plane_mm = cv::Rect2d(plane[0], plane[1], plane[2], plane[3]);
  if (fs["markers"].isInt()) mapping.markers = static_cast<int>(fs["markers"]);
  if (fs["reproj_px"].isReal()) mapping.reproj_px = static_cast<double>(fs["reproj_px"]);
  if (!fs["visible_rvec"].empty() || !fs["visible_tvec"].empty())
    mapping.surface_to_visible = ReadPose(fs.root(), "visible_rvec", "visible_tvec", path);
  if (!fs["mesh"].empty()) {
    if (!fs["mesh"].isString() || static_cast<std::string>(fs["mesh"]).empty())
      throw InputError(path + ": 'mesh' must be a file name");
    const std::filesystem::path mesh(static_cast<std::string>(fs["mesh"]));
    mapping.mesh_file =
        (mesh.is_absolute() ? mesh : std::filesystem::path(path).parent_path() / mesh).string();
  }
  return mapping;
}

std::optional<double> MmPerPixelAt(const SurfaceMapper& mapper, const cv::Point2d& thermal_px) {
  const auto local = mapper.LocalImageToSurface(thermal_px);
  if (!local) return std::nullopt;
  const cv::Matx23d& m = *local;
  return std::sqrt(std::abs(m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0)));
}

}  // namespace handar
