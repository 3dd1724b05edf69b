// From a touch in the thermal image to the touched point of the surface (Kurz, Thermal
// Touch, 4.3): the thermal pixel is undistorted into a ray of the thermal camera, the ray is
// carried into the surface's coordinates by the pose of the surface in the thermal camera
// (the tracked surface pose in the visible camera composed with the visible-to-thermal
// extrinsics of 3.1, tTo = tTv · vTo), and intersected with the surface's triangle mesh.
// Surface coordinates are millimetres, x right, y down along the surface, z into it (the
// frame of thermal/widget_layout.h, and of OpenCV's camera looking at the surface).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vision/camera_model.h"

namespace handar {

// A rigid transform x' = rotation · x + translation (mm).
struct RigidPose {
  cv::Matx33d rotation = cv::Matx33d::eye();
  cv::Vec3d translation = {0, 0, 0};

  static RigidPose FromRvecTvec(const cv::Vec3d& rvec, const cv::Vec3d& tvec);
  cv::Vec3d Rvec() const;
  cv::Vec3d Apply(const cv::Vec3d& x) const { return rotation * x + translation; }
  RigidPose Inverse() const;
  // (this · inner)(x) = this(inner(x)).
  RigidPose Compose(const RigidPose& inner) const;
};

struct SurfaceMesh {
  std::vector<cv::Vec3d> vertices;   // surface coordinates, mm
  std::vector<cv::Vec3i> triangles;  // vertex indices
};

// The rectangle `rect_mm` of the plane z = 0 as two triangles.
SurfaceMesh PlaneMesh(const cv::Rect2d& rect_mm);

struct SurfaceHit {
  cv::Vec3d point_mm;  // on the mesh, surface coordinates
  double distance_mm;  // from the thermal camera's centre along the ray
  int triangle;
};

// Nearest intersection of the ray origin + s·direction (s > 0) with the mesh
// (Möller-Trumbore, both faces).
std::optional<SurfaceHit> IntersectRay(const SurfaceMesh& mesh, const cv::Vec3d& origin,
                                       const cv::Vec3d& direction);

class SurfaceMapper {
 public:
  SurfaceMapper(const CameraModel& thermal, SurfaceMesh mesh);
  // Pose of the surface in the thermal camera (surface → thermal camera), per frame for a
  // moving camera or surface.
  void SetSurfacePose(const RigidPose& surface_to_thermal) {
    surface_to_thermal_ = surface_to_thermal;
  }
  const RigidPose& surface_pose() const { return surface_to_thermal_; }
  const CameraModel& thermal() const { return thermal_; }
  // The surface point seen at a thermal pixel; nullopt when the ray misses the mesh.
  std::optional<SurfaceHit> MapPixel(const cv::Point2d& thermal_px) const;
  // The thermal pixel where a surface point appears (with lens distortion).
  cv::Point2d ProjectToThermal(const cv::Vec3d& surface_mm) const;
  // The 2x3 affine map thermal px → surface mm (x, y) that best fits the mapping around
  // `thermal_px` (for the touch detector's residual-heat memory); nullopt off the mesh.
  std::optional<cv::Matx23d> LocalImageToSurface(const cv::Point2d& thermal_px) const;

 private:
  CameraModel thermal_;
  SurfaceMesh mesh_;
  RigidPose surface_to_thermal_;
};

// A located surface for a fixed thermal camera: the thermal camera, the surface's pose in
// it and the plane's extent. File: OpenCV FileStorage YAML with a `thermal` camera map,
// `surface_rvec`, `surface_tvec` (surface → thermal camera, mm), `plane_mm` [x, y, w, h],
// and `markers`, `reproj_px` from the tracking that located it. Optional: `visible_rvec`,
// `visible_tvec` (surface → visible camera, mm: where the AR view draws the widgets) and
// `mesh`, a triangle mesh file (OBJ, glTF) in surface millimetres that replaces the plane
// (a relative path is taken from the surface file's folder; the app loads it).
struct SurfaceMapping {
  CameraModel thermal;
  RigidPose surface_to_thermal;
  cv::Rect2d plane_mm;
  int markers = 0;
  double reproj_px = 0;
  std::optional<RigidPose> surface_to_visible;
  std::string mesh_file;  // empty: the plane
  SurfaceMesh mesh;       // loaded from mesh_file; empty: PlaneMesh(plane_mm)

  SurfaceMapper Mapper() const;
};

std::string SurfaceMappingYaml(const SurfaceMapping& mapping);
// InputError naming the file when it is missing, not FileStorage or lacks a field.
SurfaceMapping ReadSurfaceMapping(const std::string& path);

// Surface millimetres per thermal pixel around `thermal_px` (the square root of the local
// map's area factor); nullopt off the mesh.
std::optional<double> MmPerPixelAt(const SurfaceMapper& mapper, const cv::Point2d& thermal_px);

}  // namespace handar
