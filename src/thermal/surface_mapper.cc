#include "thermal/surface_mapper.h"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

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

}  // namespace handar
