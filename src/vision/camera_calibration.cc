#include "vision/camera_calibration.h"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "core/errors.h"

namespace handar {

cv::Size ParseBoardSize(const std::string& text) {
  static const std::regex kPattern("([0-9]{1,3})[xX]([0-9]{1,3})");
  std::smatch m;
  if (!std::regex_match(text, m, kPattern))
    throw InputError("--board '" + text + "': expected COLSxROWS of inner corners, e.g. 9x6");
  const cv::Size size(std::stoi(m[1]), std::stoi(m[2]));
  if (size.width < 3 || size.height < 3)
    throw InputError("--board '" + text + "': at least 3x3 inner corners");
  return size;
}

std::vector<cv::Point3f> BoardCorners(const BoardSpec& board) {
  std::vector<cv::Point3f> corners;
  corners.reserve(board.inner_corners.area());
  for (int r = 0; r < board.inner_corners.height; ++r)
    for (int c = 0; c < board.inner_corners.width; ++c)
      corners.emplace_back(static_cast<float>(c * board.square_mm),
                           static_cast<float>(r * board.square_mm), 0.f);
  return corners;
}

ChessboardDetector::ChessboardDetector(const ChessboardParams& params, const BoardSpec& board)
    : params_(params), board_(board) {
  ValidateParams(params_, "calibration");
  if (!(board_.square_mm > 0)) throw InputError("board square size must be positive");
}

BoardView ChessboardDetector::Detect(const cv::Mat& image) {
  if (image.channels() == 3)
    cv::cvtColor(image, gray_, cv::COLOR_BGR2GRAY);
  else
    image.copyTo(gray_);
  BoardView view;
  const int flags =
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
  if (!cv::findChessboardCorners(gray_, board_.inner_corners, view.corners, flags)) {
    view.corners.clear();
    view.rejected = "no " + std::to_string(board_.inner_corners.width) + "x" +
                    std::to_string(board_.inner_corners.height) + " board found";
    return view;
  }
  const int half = (params_.subpix_window - 1) / 2;
  cv::cornerSubPix(gray_, view.corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
  view.edge_width_px =
      cv::estimateChessboardSharpness(gray_, board_.inner_corners, view.corners)[0];
  if (!(view.edge_width_px <= params_.max_edge_width_px)) {
    char why[128];
    std::snprintf(why, sizeof why, "board too blurred (edge width %.1f px > %.1f px)",
                  view.edge_width_px, params_.max_edge_width_px);
    view.rejected = why;
    view.corners.clear();
  }
  return view;
}

CalibrationResult CalibrateCamera(const ChessboardParams& params, const BoardSpec& board,
                                  const std::vector<std::vector<cv::Point2f>>& views,
                                  cv::Size image_size) {
  ValidateParams(params, "calibration");
  if (static_cast<int>(views.size()) < params.min_views)
    throw InputError("only " + std::to_string(views.size()) + " usable view(s); at least " +
                     std::to_string(params.min_views) + " needed");
  const std::vector<std::vector<cv::Point3f>> objects(views.size(), BoardCorners(board));
  int flags = 0;
  if (params.fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  if (params.zero_tangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  cv::Mat k = cv::Mat::eye(3, 3, CV_64F), dist, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_intrinsic, std_extrinsic;
  CalibrationResult result;
  result.camera.avg_reprojection_error =
      cv::calibrateCamera(objects, views, image_size, k, dist, rvecs, tvecs, std_intrinsic,
                          std_extrinsic, per_view, flags);
  result.camera.camera_matrix = cv::Matx33d(k);
  result.camera.distortion = dist.reshape(1, static_cast<int>(dist.total())).clone();
  result.camera.image_size = image_size;
  for (int i = 0; i < per_view.rows; ++i) result.per_view_errors.push_back(per_view.at<double>(i));
  for (size_t i = 0; i < rvecs.size(); ++i) {
    result.rvecs.emplace_back(rvecs[i]);
    result.tvecs.emplace_back(tvecs[i]);
  }
  return result;
}

double MeanCornerDistance(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  if (a.size() != b.size() || a.empty()) return std::numeric_limits<double>::infinity();
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += cv::norm(a[i] - b[i]);
  return sum / static_cast<double>(a.size());
}

SteadyBoardCollector::SteadyBoardCollector(const ChessboardParams& params) : params_(params) {
  ValidateParams(params_, "calibration");
}

bool SteadyBoardCollector::Offer(const std::vector<cv::Point2f>& corners) {
  if (corners.empty()) {
    still_frames_ = 0;
    previous_.clear();
    return false;
  }
  const bool still = MeanCornerDistance(corners, previous_) <= params_.steady_max_motion_px;
  still_frames_ = still ? still_frames_ + 1 : 1;
  previous_ = corners;
  if (still_frames_ < params_.steady_frames) return false;
  for (const auto& view : taken_)
    if (MeanCornerDistance(corners, view) < params_.min_view_change_px) return false;
  taken_.push_back(corners);
  still_frames_ = 0;
  return true;
}

}  // namespace handar
