// The virtual camera that matches a calibrated OpenCV pinhole camera, so that a model
// posed with an OpenCV rvec/tvec lands on the same pixels cv::projectPoints gives.
//
// Conventions: OpenCV's camera looks down +z with y down and pixel centres at integer
// coordinates; GL's looks down -z with y up, and pixel i covers window x in [i, i+1],
// so its centre is at i + 0.5. Hence u_window = u + 0.5 and v_window = height - (v + 0.5).
#pragma once

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace handar {

struct CameraIntrinsics {
  double fx = 500, fy = 500, cx = 319.5, cy = 239.5;
  int width = 640, height = 480;
};

// GL projection for `intrinsics` with clip planes at `near` < `far` (model units along
// the optical axis). InputError on non-positive focal lengths, size or bad planes.
glm::mat4 ProjectionFromIntrinsics(const CameraIntrinsics& intrinsics, double near, double far);

// The flip diag(1, -1, -1, 1) between the OpenCV and GL camera frames (its own inverse).
glm::mat4 OpenCvToGlCamera();

// Window depth in [0, 1] (ReadDepth) to distance along the optical axis; 0 where the
// depth is 1 (nothing drawn).
void LinearizeDepth(const cv::Mat& window_depth, double near, double far, cv::Mat* metric);

}  // namespace handar
