// Camera calibration on a chessboard (Zhang's method, 004 section 3.3): inner corners
// found and refined to sub-pixel, views rejected when the board is missing or blurred,
// then cv::calibrateCamera over the views kept. SteadyBoardCollector picks views from a
// live stream: a view is taken once the board has held still for a few frames and sits
// somewhere new.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/params.h"
#include "vision/camera_model.h"

namespace handar {

struct ChessboardParams {
  // Edge width in pixels (cv::estimateChessboardSharpness) above which a view is too
  // blurred to use; sharp boards measure 2-4 px.
  double max_edge_width_px = 6.0;
  int subpix_window = 11;     // cornerSubPix half-window is (subpix_window - 1) / 2
  bool fix_aspect_ratio = false;
  bool zero_tangential = false;
  int min_views = 3;
  // Steady-board collection from a stream.
  int steady_frames = 5;             // frames the board must hold still
  double steady_max_motion_px = 1.5;  // largest mean corner move between steady frames
  double min_view_change_px = 40;     // mean corner distance to every view taken so far

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("max_edge_width_px", self.max_edge_width_px, RealRange{0.5, 100},
      "views whose board edges are wider than this (blur) are rejected, px");
    v("subpix_window", self.subpix_window, IntRange{3, 61}, "sub-pixel corner window, px");
    v("fix_aspect_ratio", self.fix_aspect_ratio, "calibrate with fx = fy");
    v("zero_tangential", self.zero_tangential, "calibrate without tangential distortion");
    v("min_views", self.min_views, IntRange{1, 1000}, "fewest usable views to calibrate");
    v("steady_frames", self.steady_frames, IntRange{1, 1000},
      "frames the board must hold still before a view is taken (--camera)");
    v("steady_max_motion_px", self.steady_max_motion_px, RealRange{0, 1000},
      "largest mean corner motion per frame that counts as still, px");
    v("min_view_change_px", self.min_view_change_px, RealRange{0, 10000},
      "least mean corner distance from every view already taken, px");
  }
};

struct BoardSpec {
  cv::Size inner_corners;  // columns x rows of inner corners, e.g. 9x6
  double square_mm = 0;
};

// "9x6" → 9 columns, 6 rows; InputError otherwise.
cv::Size ParseBoardSize(const std::string& text);

// Board corners in the board frame (mm, z = 0), row by row as findChessboardCorners
// orders them.
std::vector<cv::Point3f> BoardCorners(const BoardSpec& board);

struct BoardView {
  std::vector<cv::Point2f> corners;  // empty when rejected
  std::string rejected;              // why, empty when usable
  double edge_width_px = 0;          // sharpness measure, 0 when not found
};

class ChessboardDetector {
 public:
  ChessboardDetector(const ChessboardParams& params, const BoardSpec& board);
  // image: CV_8UC1 or CV_8UC3.
  BoardView Detect(const cv::Mat& image);

 private:
  ChessboardParams params_;
  BoardSpec board_;
  cv::Mat gray_;
};

struct CalibrationResult {
  CameraModel camera;
  std::vector<double> per_view_errors;  // RMS per view, pixels
  std::vector<cv::Vec3d> rvecs, tvecs;  // board → camera per view, mm
};

// Zhang calibration over the usable views. InputError with fewer than min_views.
CalibrationResult CalibrateCamera(const ChessboardParams& params, const BoardSpec& board,
                                  const std::vector<std::vector<cv::Point2f>>& views,
                                  cv::Size image_size);

// Picks views from a stream of detections (an empty corner list = board not found).
class SteadyBoardCollector {
 public:
  explicit SteadyBoardCollector(const ChessboardParams& params);
  // True when this frame's corners should be taken as a calibration view.
  bool Offer(const std::vector<cv::Point2f>& corners);
  int views_taken() const { return static_cast<int>(taken_.size()); }

 private:
  ChessboardParams params_;
  std::vector<cv::Point2f> previous_;
  int still_frames_ = 0;
  std::vector<std::vector<cv::Point2f>> taken_;
};

// Mean distance between corresponding corners; infinity when the sizes differ.
double MeanCornerDistance(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b);

}  // namespace handar
