// Warm regions of several thermal views mapped onto the object's mesh and fused into
// contact points (002, "Methods"): each region's centre is cast as a ray from its camera
// into the mesh; a point the camera's depth buffer does not see there (self-occlusion,
// or outside the object's silhouette) is discarded; the same contact seen by several
// cameras (points within 9 mm) is kept once, from the camera whose optical axis meets
// the surface normal at the smallest angle, since calibration and detection errors grow
// with that angle. Output is in object coordinates, millimetres.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "contacts/triangle_mesh.h"
#include "contacts/warm_regions.h"
#include "core/params.h"
#include "vision/camera_model.h"

namespace handar {

struct ContactParams {
  double merge_mm = 9.0;            // 002: points of different cameras this near are one
  double max_incidence_deg = 80.0;  // viewing ray to normal; beyond, the centre is unreliable
  double depth_tolerance_mm = 3.0;  // ray hit vs the depth buffer at the centre's pixel
  double min_radius_mm = 1.5;
  double max_radius_mm = 15.0;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("merge_mm", self.merge_mm, RealRange{0, 1000}, "contacts nearer than this are one, mm");
    v("max_incidence_deg", self.max_incidence_deg, RealRange{1, 90},
      "largest angle between viewing ray and surface normal");
    v("depth_tolerance_mm", self.depth_tolerance_mm, RealRange{0.01, 1000},
      "ray hit against the depth buffer, mm");
    v("min_radius_mm", self.min_radius_mm, RealRange{0, 1000}, "smallest contact radius");
    v("max_radius_mm", self.max_radius_mm, RealRange{0, 1000}, "largest contact radius");
  }
};

// One thermal camera: calibration and the pose mapping object millimetres to the camera
// (OpenCV convention, x_camera = R(rvec) x_object + tvec).
struct ContactCamera {
  CameraModel model;
  cv::Vec3d rvec, tvec;
};

// A region's point on the object as one camera sees it.
struct ContactCandidate {
  int camera = 0;
  cv::Point2d pixel;  // region centre in that camera's image
  Eigen::Vector3d position_mm{0, 0, 0};
  Eigen::Vector3d normal{0, 0, 1};  // facing the camera
  double radius_mm = 0;
  double axis_angle_deg = 0;  // optical axis to surface normal (fusion order, 002)
  double ray_angle_deg = 0;   // viewing ray to surface normal (foreshortening)
  double peak_c = 0;
};

// Why a region was not mapped, counted per camera.
struct MappingRejections {
  int outside_object = 0;  // no mesh under the centre: no depth there or the ray misses
  int occluded = 0;        // the ray's hit is not the surface the depth buffer holds
  int grazing = 0;         // seen beyond max_incidence_deg
  int size = 0;            // radius outside [min_radius_mm, max_radius_mm]
};

struct Contact {
  ContactCandidate best;     // the view kept
  std::vector<int> cameras;  // every camera that saw it, `best.camera` first
};

class ContactMapper {
 public:
  ContactMapper(const ContactParams& params, const TriangleMesh* mesh);

  // Appends the candidates of `regions` seen by `camera` (index `camera_index`);
  // `depth` is the mesh's distance along the optical axis per pixel (CV_32F, 0 where no
  // mesh is drawn), rendered for the undistorted pinhole of `camera`.
  void Map(int camera_index, const ContactCamera& camera, const cv::Mat& depth,
           const std::vector<WarmRegion>& regions, std::vector<ContactCandidate>* candidates,
           MappingRejections* rejections) const;

  // Greedy fusion in order of axis angle: a candidate within merge_mm of a kept contact
  // joins it, otherwise it starts a new one.
  std::vector<Contact> Fuse(const std::vector<ContactCandidate>& candidates) const;

 private:
  ContactParams params_;
  const TriangleMesh* mesh_;
};

}  // namespace handar
