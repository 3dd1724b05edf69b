#include "contacts/contact_mapper.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "core/errors.h"

namespace handar {
namespace {

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace

ContactMapper::ContactMapper(const ContactParams& params, const TriangleMesh* mesh)
    : params_(params), mesh_(mesh) {
  ValidateParams(params_, "contacts");
  if (params_.min_radius_mm > params_.max_radius_mm)
    throw InputError("config: contacts.min_radius_mm is above contacts.max_radius_mm");
}

void ContactMapper::Map(int camera_index, const ContactCamera& camera, const cv::Mat& depth,
                        const std::vector<WarmRegion>& regions,
                        std::vector<ContactCandidate>* candidates,
                        MappingRejections* rejections) const {
  if (regions.empty()) return;
  CV_Assert(depth.type() == CV_32F);
  cv::Matx33d rotation;
  cv::Rodrigues(camera.rvec, rotation);
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = rotation(i, j);
  const Eigen::Vector3d t(camera.tvec[0], camera.tvec[1], camera.tvec[2]);
  const Eigen::Vector3d center = -r.transpose() * t;  // the camera in object coordinates
  const Eigen::Vector3d axis = r.transpose() * Eigen::Vector3d::UnitZ();

  // Region centres to normalised image coordinates, undoing the lens distortion.
  std::vector<cv::Point2d> pixels, normalised;
  for (const WarmRegion& region : regions) pixels.push_back(region.center);
  cv::undistortPoints(pixels, normalised, camera.model.camera_matrix, camera.model.distortion);
  const double f = (camera.model.fx() + camera.model.fy()) / 2;
  for (size_t k = 0; k < regions.size(); ++k) {
    const Eigen::Vector3d ray_camera(normalised[k].x, normalised[k].y, 1.0);
    // The undistorted pixel: where the pinhole depth buffer holds this ray.
    const int u =
        static_cast<int>(std::lround(camera.model.fx() * ray_camera.x() + camera.model.cx()));
    const int v =
        static_cast<int>(std::lround(camera.model.fy() * ray_camera.y() + camera.model.cy()));
    const float seen =
        (u >= 0 && v >= 0 && u < depth.cols && v < depth.rows) ? depth.at<float>(v, u) : 0.0f;
    const Eigen::Vector3d direction = (r.transpose() * ray_camera).normalized();
    RayHit hit;
    if (seen <= 0 || !mesh_->Intersect(center, direction, &hit)) {
      ++rejections->outside_object;
      continue;
    }
    const double hit_z = (r * hit.point + t).z();
    if (std::abs(hit_z - seen) > params_.depth_tolerance_mm) {
      ++rejections->occluded;
      continue;
    }
    ContactCandidate c;
    c.camera = camera_index;
    c.pixel = regions[k].center;
    c.position_mm = hit.point;
    c.normal = hit.normal;
    c.ray_angle_deg = AngleDeg(-direction, hit.normal);
    c.axis_angle_deg = AngleDeg(-axis, hit.normal);
    c.peak_c = regions[k].peak_c;
    if (c.ray_angle_deg > params_.max_incidence_deg) {
      ++rejections->grazing;
      continue;
    }
    // A disc of radius R seen at angle a covers pi R^2 cos(a) in the image plane.
    const double cos_angle = std::max(std::cos(c.ray_angle_deg * M_PI / 180.0), 0.1);
    c.radius_mm = regions[k].radius_px * hit_z / f / std::sqrt(cos_angle);
    if (c.radius_mm < params_.min_radius_mm || c.radius_mm > params_.max_radius_mm) {
      ++rejections->size;
      continue;
    }
    candidates->push_back(c);
  }
}

std::vector<Contact> ContactMapper::Fuse(const std::vector<ContactCandidate>& candidates) const {
  std::vector<size_t> order(candidates.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return candidates[a].axis_angle_deg < candidates[b].axis_angle_deg;
  });
  std::vector<Contact> contacts;
  for (size_t i : order) {
    const ContactCandidate& c = candidates[i];
    Contact* near = nullptr;
    double nearest = params_.merge_mm;
    for (Contact& kept : contacts) {
      const double d = (kept.best.position_mm - c.position_mm).norm();
      if (d <= nearest) {
        nearest = d;
        near = &kept;
      }
    }
    if (near) {
      if (std::find(near->cameras.begin(), near->cameras.end(), c.camera) == near->cameras.end())
        near->cameras.push_back(c.camera);
    } else {
      contacts.push_back({c, {c.camera}});
    }
  }
  return contacts;
}

}  // namespace handar
