// Measuring a user's own hand model (004 section 3.3, Fig. 5): the outstretched left
// hand lies palm down on the plane of a chessboard that stays fully in view. Each view
// gives the board's pose; the fingertips and the palm centre, seen in several views,
// are triangulated in the board frame (the point nearest to all their viewing rays),
// and the layout is moved into the hand frame with z the board normal pointing away
// from the camera (the palm faces the board).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "vision/camera_calibration.h"
#include "vision/camera_model.h"
#include "vision/hand_model.h"

namespace handar {

struct HandCalibrationView {
  std::vector<cv::Point2f> board_corners;  // as ChessboardDetector finds them
  std::array<cv::Point2f, 5> fingertips;   // thumb→little, pixels
  cv::Point2f palm_center;
};

struct HandCalibrationResult {
  HandModel model;
  std::array<double, 6> ray_residual_mm{};  // RMS distance of each point to its rays
  double reproj_px = 0;                     // RMS reprojection of the model over all views
};

// InputError with fewer than two views, or when the rays are too close to parallel to
// fix a point (the views must differ by a few degrees at least).
HandCalibrationResult CalibrateHand(const CameraModel& camera, const BoardSpec& board,
                                    const std::vector<HandCalibrationView>& views);

}  // namespace handar
