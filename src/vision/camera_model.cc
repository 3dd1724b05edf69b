#include "vision/camera_model.h"

#include <cmath>

#include "core/errors.h"
#include "vision/file_storage.h"

namespace handar {
namespace {

int ReadPositiveInt(const cv::FileNode& fs, const char* key, const std::string& path) {
  const cv::FileNode node = fs[key];
  if (node.empty() || !node.isInt())
    throw InputError(path + ": camera file has no integer '" + key + "'");
  const int value = static_cast<int>(node);
  if (value <= 0) throw InputError(path + ": '" + key + "' must be positive");
  return value;
}

}  // namespace

CameraModel ReadCameraModel(const std::string& path) {
  cv::FileStorage fs;
  OpenFileStorage(path, "camera file", &fs);
  return ReadCameraModel(fs.root(), path);
}

CameraModel ReadCameraModel(const cv::FileNode& fs, const std::string& path) {
  CameraModel model;
  const cv::Mat k = ReadSmallMatrix(fs, "camera_matrix", path);
  if (k.rows != 3 || k.cols != 3) throw InputError(path + ": 'camera_matrix' must be 3x3");
  model.camera_matrix = cv::Matx33d(k);
  if (!(model.fx() > 0 && model.fy() > 0))
    throw InputError(path + ": 'camera_matrix' focal lengths must be positive");
  const cv::Mat d = ReadSmallMatrix(fs, "distortion_coefficients", path);
  const int n = static_cast<int>(d.total());
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    throw InputError(path + ": 'distortion_coefficients' must hold 4, 5, 8, 12 or 14 values, not " +
                     std::to_string(n));
  model.distortion = d.reshape(1, n).clone();
  model.image_size = {ReadPositiveInt(fs, "image_width", path),
                      ReadPositiveInt(fs, "image_height", path)};
  const cv::FileNode error = fs["avg_reprojection_error"];
  if (error.isReal() || error.isInt()) model.avg_reprojection_error = static_cast<double>(error);
  return model;
}

std::string CameraModelYaml(const CameraModel& model, const CalibrationReport* report) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  if (report) {
    fs << "board_width" << report->board_cols;
    fs << "board_height" << report->board_rows;
    fs << "square_size_mm" << report->square_mm;
    fs << "nframes" << static_cast<int>(report->per_view_errors.size());
  }
  WriteCameraModel(model, &fs);
  if (report && !report->per_view_errors.empty())
    fs << "per_view_reprojection_errors" << cv::Mat(report->per_view_errors);
  return fs.releaseAndGetString();
}

void WriteCameraModel(const CameraModel& model, cv::FileStorage* fs) {
  *fs << "image_width" << model.image_size.width;
  *fs << "image_height" << model.image_size.height;
  *fs << "camera_matrix" << cv::Mat(model.camera_matrix);
  *fs << "distortion_coefficients" << model.distortion;
  *fs << "avg_reprojection_error" << model.avg_reprojection_error;
}

void CheckFrameSize(const CameraModel& model, cv::Size frame_size, const std::string& origin) {
  if (frame_size != model.image_size)
    throw InputError(origin + ": frame is " + std::to_string(frame_size.width) + "x" +
                     std::to_string(frame_size.height) + " but the camera was calibrated at " +
                     std::to_string(model.image_size.width) + "x" +
                     std::to_string(model.image_size.height));
}

}  // namespace handar
