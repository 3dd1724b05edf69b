#include "render/camera.h"

#include <opencv2/calib3d.hpp>

#include "core/errors.h"

namespace handar {

glm::mat4 ProjectionFromIntrinsics(const CameraIntrinsics& k, double near, double far) {
  if (!(k.fx > 0 && k.fy > 0) || k.width <= 0 || k.height <= 0)
    throw InputError("render: camera intrinsics need positive fx, fy, width and height");
  if (!(near > 0 && far > near)) throw InputError("render: camera clip planes need 0 < near < far");
  const double w = k.width, h = k.height;
  glm::mat4 p(0.0f);  // column-major: p[column][row]
  p[0][0] = static_cast<float>(2 * k.fx / w);
  p[2][0] = static_cast<float>(1 - 2 * (k.cx + 0.5) / w);
  p[1][1] = static_cast<float>(2 * k.fy / h);
  p[2][1] = static_cast<float>(2 * (k.cy + 0.5) / h - 1);
  p[2][2] = static_cast<float>(-(far + near) / (far - near));
  p[3][2] = static_cast<float>(-2 * far * near / (far - near));
  p[2][3] = -1.0f;
  return p;
}

glm::mat4 OpenCvToGlCamera() { return glm::mat4(1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1); }

void LinearizeDepth(const cv::Mat& window_depth, double near, double far, cv::Mat* metric) {
  CV_Assert(window_depth.type() == CV_32FC1);
  metric->create(window_depth.size(), CV_32FC1);
  for (int y = 0; y < window_depth.rows; ++y) {
    const float* d = window_depth.ptr<float>(y);
    float* z = metric->ptr<float>(y);
    for (int x = 0; x < window_depth.cols; ++x) {
      const double ndc = 2.0 * d[x] - 1.0;
      z[x] = d[x] >= 1.0f ? 0.0f
                          : static_cast<float>(2 * far * near / (far + near - ndc * (far - near)));
    }
  }
}

}  // namespace handar
