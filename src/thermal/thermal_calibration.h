// Calibration of a visible and a thermal camera that look at the same surface (Kurz,
// Thermal Touch, 3.1): a chessboard-like pattern seen by both (cardboard with square holes
// over a warm dark screen: the holes are dark in the visible image and warm in the thermal
// one) gives corner pairs; each camera's intrinsics come from Zhang's method, then the
// rigid transform from the visible to the thermal camera (tTv) from cv::stereoCalibrate
// with the intrinsics fixed. The file is OpenCV FileStorage YAML: maps `visible` and
// `thermal` (the keys of a camera file, vision/camera_model.h), `rotation` (3x3) and
// `translation` (3x1, mm) with x_thermal = rotation · x_visible + translation, and
// `stereo_rms_px`, `views`.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thermal/surface_mapper.h"
#include "vision/camera_calibration.h"
#include "vision/camera_model.h"

namespace handar {

struct ThermalRig {
  CameraModel visible;
  CameraModel thermal;
  RigidPose visible_to_thermal;  // tTv
  double stereo_rms_px = 0;      // RMS reprojection error of the joint fit, both cameras
  int views = 0;
};

// `visible_views[i]` and `thermal_views[i]` are the board corners (BoardCorners order) of
// one pose of the board in both cameras. InputError when they differ in number or there
// are fewer than params.min_views pairs.
ThermalRig CalibrateThermalRig(const ChessboardParams& params, const BoardSpec& board,
                               const std::vector<std::vector<cv::Point2f>>& visible_views,
                               const std::vector<std::vector<cv::Point2f>>& thermal_views,
                               cv::Size visible_size, cv::Size thermal_size);

std::string ThermalRigYaml(const ThermalRig& rig);
// InputError naming the file when it is missing, not FileStorage, or lacks a field.
ThermalRig ReadThermalRig(const std::string& path);

// A thermal frame (CV_16UC1 centikelvin or CV_32F) as an 8-bit image for the pattern
// detector: stretched between its 1st and 99th percentile, warm dark (as the holes look to
// the visible camera).
cv::Mat ThermalPatternImage(const cv::Mat& thermal);

// Detectors may start a board's corner list at either end (the board turned by 180
// degrees); both cameras must agree. The calibration pattern has a dark square (a
// hole) outside the first corner and, with an odd by even number of squares, a light one
// outside the last: the list is reversed when the image shows the opposite.
// `gray` is the 8-bit image the corners were found in (holes dark).
void OrderFromDarkCorner(const cv::Mat& gray, const BoardSpec& board,
                         std::vector<cv::Point2f>* corners);

// The board's inner corners in a thermal frame (BoardCorners order, thermal pixels), empty
// when the board is not found. At 160x120 a board's squares span only 5-10 blurred pixels,
// where the classic detector fails: the pattern image is enlarged 2x and searched with
// OpenCV's sector-based detector (findChessboardCornersSB, sub-pixel by itself).
std::vector<cv::Point2f> DetectThermalPattern(const cv::Mat& thermal, const BoardSpec& board);

}  // namespace handar
