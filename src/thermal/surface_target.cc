#include "thermal/surface_target.h"

#include <cmath>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"

namespace handar {

cv::Ptr<cv::aruco::Dictionary> ArucoDictionary(const std::string& name) {
  static const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME> kNames = {
      {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
      {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
      {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
      {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
      {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
      {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
      {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL}};
  const auto it = kNames.find(name);
  if (it == kNames.end()) throw InputError("unknown ArUco dictionary '" + name + "'");
  return cv::aruco::getPredefinedDictionary(it->second);
}

cv::Ptr<cv::aruco::Board> SurfaceTargetBoard(const SurfaceTargetSpec& spec) {
  if (spec.markers_x < 1 || spec.markers_y < 1 || !(spec.marker_mm > 0) ||
      !(spec.separation_mm >= 0))
    throw InputError("surface target: markers, marker size and separation must be positive");
  cv::Ptr<cv::aruco::Dictionary> dictionary = ArucoDictionary(spec.dictionary);
  if (spec.first_id < 0 ||
      spec.first_id + spec.markers_x * spec.markers_y > dictionary->bytesList.rows)
    throw InputError("surface target: marker ids beyond " + spec.dictionary);
  std::vector<std::vector<cv::Point3f>> corners;
  std::vector<int> ids;
  const double pitch = spec.marker_mm + spec.separation_mm;
  for (int row = 0; row < spec.markers_y; ++row)
    for (int column = 0; column < spec.markers_x; ++column) {
      const float x = static_cast<float>(spec.origin_mm.x + column * pitch);
      const float y = static_cast<float>(spec.origin_mm.y + row * pitch);
      const float s = static_cast<float>(spec.marker_mm);
      corners.push_back({{x, y, 0}, {x + s, y, 0}, {x + s, y + s, 0}, {x, y + s, 0}});
      ids.push_back(spec.first_id + row * spec.markers_x + column);
    }
  return cv::aruco::Board::create(corners, dictionary, ids);
}

cv::Mat DrawSurfaceTarget(const SurfaceTargetSpec& spec, const cv::Rect2d& area_mm,
                          double px_per_mm) {
  cv::Ptr<cv::aruco::Board> board = SurfaceTargetBoard(spec);
  cv::Mat image(static_cast<int>(std::lround(area_mm.height * px_per_mm)),
                static_cast<int>(std::lround(area_mm.width * px_per_mm)), CV_8UC1, cv::Scalar(255));
  const int side = static_cast<int>(std::lround(spec.marker_mm * px_per_mm));
  for (size_t i = 0; i < board->ids.size(); ++i) {
    const cv::Point3f& top_left = board->objPoints[i][0];
    const cv::Rect at(static_cast<int>(std::lround((top_left.x - area_mm.x) * px_per_mm)),
                      static_cast<int>(std::lround((top_left.y - area_mm.y) * px_per_mm)), side,
                      side);
    if ((at & cv::Rect(0, 0, image.cols, image.rows)) != at)
      throw InputError("surface target: marker " + std::to_string(board->ids[i]) +
                       " lies outside the drawn area");
    cv::Mat marker;
    cv::aruco::drawMarker(board->dictionary, board->ids[i], side, marker, 1);
    marker.copyTo(image(at));
  }
  return image;
}

SurfaceTracker::SurfaceTracker(const SurfaceTargetSpec& spec, const CameraModel& visible)
    : spec_(spec),
      visible_(visible),
      board_(SurfaceTargetBoard(spec)),
      detector_(cv::aruco::DetectorParameters::create()) {
  detector_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
}

std::optional<SurfaceObservation> SurfaceTracker::Track(const cv::Mat& visible_frame,
                                                        int min_markers) {
  std::vector<std::vector<cv::Point2f>> corners, rejected;
  std::vector<int> ids;
  cv::aruco::detectMarkers(visible_frame, board_->dictionary, corners, ids, detector_, rejected);
  if (ids.empty()) return std::nullopt;
  std::vector<cv::Point3f> object_points;
  std::vector<cv::Point2f> image_points;
  cv::aruco::getBoardObjectAndImagePoints(board_, corners, ids, object_points, image_points);
  const int markers = static_cast<int>(object_points.size() / 4);
  if (markers < min_markers) return std::nullopt;
  cv::Vec3d rvec, tvec;
  cv::Mat k(visible_.camera_matrix);
  // IPPE suits the coplanar corners; the iterative refinement then uses all of them.
  if (!cv::solvePnP(object_points, image_points, k, visible_.distortion, rvec, tvec, false,
                    cv::SOLVEPNP_IPPE))
    return std::nullopt;
  cv::solvePnPRefineLM(object_points, image_points, k, visible_.distortion, rvec, tvec);
  std::vector<cv::Point2f> reprojected;
  cv::projectPoints(object_points, rvec, tvec, k, visible_.distortion, reprojected);
  double sum = 0;
  for (size_t i = 0; i < reprojected.size(); ++i) {
    const cv::Point2f d = reprojected[i] - image_points[i];
    sum += d.dot(d);
  }
  SurfaceObservation observation;
  observation.surface_to_camera = RigidPose::FromRvecTvec(rvec, tvec);
  observation.markers = markers;
  observation.reproj_px = std::sqrt(sum / static_cast<double>(reprojected.size()));
  return observation;
}

}  // namespace handar
