// A calibrated pinhole camera with lens distortion, as OpenCV's calibrateCamera gives
// it (004 section 3.3: K of eq. 7, calibrated offline on a planar grid), and its file
// form: OpenCV FileStorage YAML with camera_matrix, distortion_coefficients,
// image_width, image_height and avg_reprojection_error, which OpenCV's own calibration
// samples read and write.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handar {

struct CameraModel {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  cv::Mat distortion = cv::Mat::zeros(5, 1, CV_64F);  // k1 k2 p1 p2 [k3 ...], CV_64F column
  cv::Size image_size;
  double avg_reprojection_error = 0;  // RMS of the calibration, pixels

  double fx() const { return camera_matrix(0, 0); }
  double fy() const { return camera_matrix(1, 1); }
  double cx() const { return camera_matrix(0, 2); }
  double cy() const { return camera_matrix(1, 2); }
};

// Extra per-view results written beside the model (OpenCV's sample writes the same).
struct CalibrationReport {
  std::vector<double> per_view_errors;  // RMS per view, pixels
  int board_cols = 0, board_rows = 0;
  double square_mm = 0;
};

// Reads a camera file. InputError naming the file when it is missing, not FileStorage
// YAML (vision/file_storage.h), or lacks camera_matrix (3x3), distortion_coefficients (4, 5, 8, 12 or 14
// values), image_width or image_height, or holds non-finite or non-positive values.
CameraModel ReadCameraModel(const std::string& path);

// The same fields read from a map inside a file (e.g. one camera of a camera pair);
// `origin` names the file and the map in errors.
CameraModel ReadCameraModel(const cv::FileNode& node, const std::string& origin);

// Writes the fields of `model` into the map being written (the keys ReadCameraModel reads).
void WriteCameraModel(const CameraModel& model, cv::FileStorage* fs);

// The YAML text of `model` (and `report` when given).
std::string CameraModelYaml(const CameraModel& model, const CalibrationReport* report = nullptr);

// InputError when a frame of `frame_size` did not come from the calibrated camera size.
void CheckFrameSize(const CameraModel& model, cv::Size frame_size, const std::string& origin);

}  // namespace handar
