// The surface's pose in the visible camera (Kurz, Thermal Touch, 3.2 and 4.3) from a known
// planar target printed on it: a grid of ArUco markers whose placement on the surface is
// known, so the markers seen in one visible frame give the pose of the surface's
// coordinate frame (thermal/surface_mapper.h) by cv::aruco::estimatePoseBoard. Tracking
// every frame follows a moving camera; one frame taken when the GUI is placed is the
// "instantly captured reference" of a spray-on GUI (section 6).
#pragma once

#include <opencv2/aruco.hpp>
#include <optional>
#include <string>

#include "thermal/surface_mapper.h"
#include "vision/camera_model.h"

namespace handar {

struct SurfaceTargetSpec {
  std::string dictionary = "DICT_4X4_50";
  int markers_x = 4;               // markers per row
  int markers_y = 1;               // rows of markers
  double marker_mm = 30;           // side of one marker's black square
  double separation_mm = 10;       // gap between neighbouring markers
  cv::Point2d origin_mm = {0, 0};  // the first marker's top-left corner in surface mm
  int first_id = 0;                // ids run row by row from here

  double width_mm() const { return markers_x * marker_mm + (markers_x - 1) * separation_mm; }
  double height_mm() const { return markers_y * marker_mm + (markers_y - 1) * separation_mm; }
};

// "DICT_4X4_50" → the predefined dictionary; InputError for another name.
cv::Ptr<cv::aruco::Dictionary> ArucoDictionary(const std::string& name);

// The target as an ArUco board in surface coordinates (corners clockwise from top-left, as
// the detector orders them, z = 0).
cv::Ptr<cv::aruco::Board> SurfaceTargetBoard(const SurfaceTargetSpec& spec);

// An image of the surface rectangle `area_mm` at `px_per_mm`, white with the target's
// markers printed in black (for simulation and for printing the target).
cv::Mat DrawSurfaceTarget(const SurfaceTargetSpec& spec, const cv::Rect2d& area_mm,
                          double px_per_mm);

struct SurfaceObservation {
  RigidPose surface_to_camera;
  int markers = 0;       // markers used
  double reproj_px = 0;  // RMS reprojection error of their corners
};

class SurfaceTracker {
 public:
  SurfaceTracker(const SurfaceTargetSpec& spec, const CameraModel& visible);
  // The surface pose in one visible frame (8-bit grey or BGR); nullopt when fewer than
  // `min_markers` markers of the target are found.
  std::optional<SurfaceObservation> Track(const cv::Mat& visible_frame, int min_markers = 1);

 private:
  SurfaceTargetSpec spec_;
  CameraModel visible_;
  cv::Ptr<cv::aruco::Board> board_;
  cv::Ptr<cv::aruco::DetectorParameters> detector_;
};

}  // namespace handar
