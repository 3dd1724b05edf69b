#include "vision/camera_model.h"

#include <cmath>
#include <filesystem>

#include "core/errors.h"

namespace handar {
namespace {

bool AllFinite(const cv::Mat& m) { return cv::checkRange(m, true, nullptr, -1e12, 1e12); }

cv::Mat ReadMatrix(const cv::FileNode& fs, const char* key, const std::string& path) {
  const cv::FileNode node = fs[key];
  if (node.empty()) throw InputError(path + ": camera file has no '" + key + "'");
  // The matrices here are 3x3 or at most 14 values: a larger header is not one of ours
  // (and must not make OpenCV allocate it).
  if (!node.isMap()) throw InputError(path + ": '" + key + "' is not an OpenCV matrix");
  const cv::FileNode rows = node["rows"], cols = node["cols"];
  const auto small = [](const cv::FileNode& n) {
    return n.isInt() && static_cast<int>(n) >= 1 && static_cast<int>(n) <= 64;
  };
  if (!small(rows) || !small(cols))
    throw InputError(path + ": '" + key + "' needs integer rows and cols of at most 64");
  cv::Mat m;
  try {
    node >> m;
  } catch (const std::exception&) {  // cv::Exception, and std::length_error from a bad node
    throw InputError(path + ": '" + key + "' is not an OpenCV matrix");
  }
  if (m.empty()) throw InputError(path + ": '" + key + "' is not an OpenCV matrix");
  m.convertTo(m, CV_64F);
  if (!AllFinite(m)) throw InputError(path + ": '" + key + "' holds a NaN or infinite value");
  return m;
}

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
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such camera file");
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const std::exception&) {
    throw InputError(path + ": not an OpenCV FileStorage (YAML/XML) camera file");
  }
  if (!fs.isOpened()) throw InputError(path + ": not an OpenCV FileStorage (YAML/XML) camera file");
  // The top level must be a map of named values (OpenCV asserts on lookups otherwise).
  if (!fs.root().isMap()) throw InputError(path + ": not a camera file (no named values)");
  return ReadCameraModel(fs.root(), path);
}

CameraModel ReadCameraModel(const cv::FileNode& fs, const std::string& path) {
  CameraModel model;
  const cv::Mat k = ReadMatrix(fs, "camera_matrix", path);
  if (k.rows != 3 || k.cols != 3) throw InputError(path + ": 'camera_matrix' must be 3x3");
  model.camera_matrix = cv::Matx33d(k);
  if (!(model.fx() > 0 && model.fy() > 0))
    throw InputError(path + ": 'camera_matrix' focal lengths must be positive");
  const cv::Mat d = ReadMatrix(fs, "distortion_coefficients", path);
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
