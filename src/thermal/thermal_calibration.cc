#include "thermal/thermal_calibration.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "vision/file_storage.h"

namespace handar {

ThermalRig CalibrateThermalRig(const ChessboardParams& params, const BoardSpec& board,
                               const std::vector<std::vector<cv::Point2f>>& visible_views,
                               const std::vector<std::vector<cv::Point2f>>& thermal_views,
                               cv::Size visible_size, cv::Size thermal_size) {
  if (visible_views.size() != thermal_views.size())
    throw InputError(std::to_string(visible_views.size()) + " visible but " +
                     std::to_string(thermal_views.size()) + " thermal view(s)");
  ThermalRig rig;
  rig.visible = CalibrateCamera(params, board, visible_views, visible_size).camera;
  rig.thermal = CalibrateCamera(params, board, thermal_views, thermal_size).camera;
  const std::vector<std::vector<cv::Point3f>> objects(visible_views.size(), BoardCorners(board));
  cv::Mat k_visible(rig.visible.camera_matrix), k_thermal(rig.thermal.camera_matrix);
  cv::Mat rotation, translation, essential, fundamental;
  rig.stereo_rms_px = cv::stereoCalibrate(
      objects, visible_views, thermal_views, k_visible, rig.visible.distortion, k_thermal,
      rig.thermal.distortion, visible_size, rotation, translation, essential, fundamental,
      cv::CALIB_FIX_INTRINSIC,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-9));
  rig.visible_to_thermal.rotation = cv::Matx33d(rotation);
  rig.visible_to_thermal.translation = cv::Vec3d(translation);
  rig.views = static_cast<int>(visible_views.size());
  return rig;
}

std::string ThermalRigYaml(const ThermalRig& rig) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "visible"
     << "{";
  WriteCameraModel(rig.visible, &fs);
  fs << "}"
     << "thermal"
     << "{";
  WriteCameraModel(rig.thermal, &fs);
  fs << "}";
  fs << "rotation" << cv::Mat(rig.visible_to_thermal.rotation);
  fs << "translation" << cv::Mat(rig.visible_to_thermal.translation);
  fs << "stereo_rms_px" << rig.stereo_rms_px;
  fs << "views" << rig.views;
  return fs.releaseAndGetString();
}

ThermalRig ReadThermalRig(const std::string& path) {
  cv::FileStorage fs;
  OpenFileStorage(path, "camera-pair calibration file", &fs);
  for (const char* key : {"visible", "thermal"})
    if (!fs[key].isMap()) throw InputError(path + ": no '" + key + "' camera map");
  ThermalRig rig;
  rig.visible = ReadCameraModel(fs["visible"], path + " (visible)");
  rig.thermal = ReadCameraModel(fs["thermal"], path + " (thermal)");
  const cv::Mat rotation = ReadSmallMatrix(fs.root(), "rotation", path);
  const cv::Mat translation = ReadSmallMatrix(fs.root(), "translation", path);
  if (rotation.rows != 3 || rotation.cols != 3 || translation.total() != 3)
    throw InputError(path + ": needs 'rotation' (3x3) and 'translation' (3 values)");
  rig.visible_to_thermal.rotation = cv::Matx33d(rotation);
  rig.visible_to_thermal.translation = cv::Vec3d(translation.reshape(1, 3));
  if (cv::norm(rig.visible_to_thermal.rotation * rig.visible_to_thermal.rotation.t() -
               cv::Matx33d::eye()) > 1e-6)
    throw InputError(path + ": 'rotation' is not a rotation matrix");
  if (fs["stereo_rms_px"].isReal()) rig.stereo_rms_px = static_cast<double>(fs["stereo_rms_px"]);
  if (fs["views"].isInt()) rig.views = static_cast<int>(fs["views"]);
  return rig;
}

cv::Mat ThermalPatternImage(const cv::Mat& thermal) {
  cv::Mat values;
  thermal.convertTo(values, CV_32F);
  std::vector<float> sorted(values.begin<float>(), values.end<float>());
  const size_t low = sorted.size() / 100, high = sorted.size() - 1 - sorted.size() / 100;
  std::nth_element(sorted.begin(), sorted.begin() + low, sorted.end());
  const float cold = sorted[low];
  std::nth_element(sorted.begin(), sorted.begin() + high, sorted.end());
  const float warm = sorted[high];
  cv::Mat gray;
  const double scale = warm > cold ? -255.0 / (warm - cold) : 0.0;
  values.convertTo(gray, CV_8U, scale, -scale * warm);
  return gray;
}

void OrderFromDarkCorner(const cv::Mat& gray, const BoardSpec& board,
                         std::vector<cv::Point2f>* corners) {
  const int columns = board.inner_corners.width;
  if (corners->size() != static_cast<size_t>(board.inner_corners.area()) || columns < 2) return;
  // The centre of the square diagonally outside a corner, from its two neighbours.
  const auto outside = [&](size_t corner, size_t along_row, size_t along_column) {
    const cv::Point2f& c = (*corners)[corner];
    return c - 0.5f * ((*corners)[along_row] - c) - 0.5f * ((*corners)[along_column] - c);
  };
  const auto level = [&](const cv::Point2f& at) {
    cv::Mat patch;
    cv::getRectSubPix(gray, cv::Size(3, 3), at, patch, CV_32F);
    return cv::mean(patch)[0];
  };
  const size_t last = corners->size() - 1;
  const double first_square = level(outside(0, 1, columns));
  const double last_square = level(outside(last, last - 1, last - columns));
  if (first_square > last_square) std::reverse(corners->begin(), corners->end());
}

std::vector<cv::Point2f> DetectThermalPattern(const cv::Mat& thermal, const BoardSpec& board) {
  constexpr double kEnlarge = 2.0;
  cv::Mat enlarged;
  const cv::Mat gray = ThermalPatternImage(thermal);
  cv::resize(gray, enlarged, cv::Size(), kEnlarge, kEnlarge, cv::INTER_CUBIC);
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCornersSB(enlarged, board.inner_corners, corners,
                                   cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE))
    return {};
  OrderFromDarkCorner(enlarged, board, &corners);
  // Pixel centres: enlarged (u + 0.5) / 2 - 0.5 in the original.
  for (cv::Point2f& c : corners)
    c = cv::Point2f(static_cast<float>((c.x + 0.5) / kEnlarge - 0.5),
                    static_cast<float>((c.y + 0.5) / kEnlarge - 0.5));
  return corners;
}

}  // namespace handar
