// A simulated visible + thermal camera pair looking at a planar surface, for the
// calibration of Kurz 3.1 and the numpad experiment of 5.2.2 with exact ground truth.
// A plane with a texture is rendered into either camera through its lens distortion
// (every output pixel's ray is intersected with the plane, 2x2 or 4x4 supersampled); the
// calibration pattern is cardboard with square holes over a warm screen: light with dark
// holes to the visible camera, cool with warm holes to the thermal one (optics blur,
// NETD noise), as paper figure 3.
#pragma once

#include <opencv2/core.hpp>

#include "synth/thermal_scene.h"
#include "thermal/thermal_calibration.h"

namespace handar {

// The rig simulated: a 640x480 webcam (f = 600 px, mild barrel distortion) and a
// Lepton-like 160x120 thermal camera (57 degree field of view, f = 147 px), 30 mm to the
// visible camera's right, turned by about 1.5 degrees.
ThermalRig SimulatedThermalRig();

// Renders the plane z = 0 of the surface frame seen by `camera` at `surface_to_camera`:
// `texture` (CV_32F, CV_8U or CV_16U, one channel) covers `texture_area_mm`; rays that
// miss it or look away from the plane see `background`. CV_32F out.
cv::Mat RenderPlane(const CameraModel& camera, const RigidPose& surface_to_camera,
                    const cv::Mat& texture, const cv::Rect2d& texture_area_mm, double background,
                    int supersample);

// The calibration pattern for `board` (inner corners) with one square of margin: 1 where
// the cardboard is, 0 in the holes, at `px_per_mm`; its area in board millimetres
// (the board frame of BoardCorners, whose first inner corner is at the origin).
cv::Mat CalibrationPatternTexture(const BoardSpec& board, double px_per_mm, cv::Rect2d* area_mm);

struct CalibrationPair {
  cv::Mat visible;  // CV_8UC1
  cv::Mat thermal;  // CV_16UC1 centikelvin
  RigidPose board_to_visible;
};

// Board poses in front of the visible camera, each keeping the whole board inside both
// images (300-500 mm away, tilted up to 35 degrees).
RigidPose RandomBoardPose(const ThermalRig& rig, const BoardSpec& board, SceneRandom* random);

// The pattern seen by both cameras at one pose, with noise drawn from `random`.
CalibrationPair RenderCalibrationPair(const ThermalRig& rig, const BoardSpec& board,
                                      const RigidPose& board_to_visible, SceneRandom* random);

// A pose of the visible camera looking at `look_at_mm` on the surface from `distance_mm`,
// its axis `tilt_deg` off the surface normal towards `azimuth_deg`, rolled by `roll_deg`
// (0: the surface's y axis points down in the image). Surface → visible camera.
RigidPose LookAtSurface(const cv::Point2d& look_at_mm, double distance_mm, double tilt_deg,
                        double azimuth_deg, double roll_deg);

// Sensor noise and 8-bit quantisation for a rendered visible image (grey levels 0-255).
cv::Mat VisibleFrame(const cv::Mat& rendered, double noise_sigma, SceneRandom* random);

}  // namespace handar
