// A GL 2D texture owned by RAII, filled from a cv::Mat: the one upload path shared by
// model textures, the camera background, the glyph atlas and widget faces.
#pragma once

#include <opencv2/core.hpp>

#include "render/gl_api.h"

namespace handar {

struct TextureParams {
  GLint wrap_s = GL_CLAMP_TO_EDGE, wrap_t = GL_CLAMP_TO_EDGE;
  GLint mag_filter = GL_LINEAR, min_filter = GL_LINEAR;
  bool srgb = false;  // colour data stored sRGB-encoded, decoded by the sampler
  bool bgra = false;  // 4-channel data is B, G, R, A (OpenCV's order), not R, G, B, A
};

class GlTexture {
 public:
  GlTexture() = default;
  ~GlTexture();
  GlTexture(const GlTexture&) = delete;
  GlTexture& operator=(const GlTexture&) = delete;

  // Uploads `image` (CV_8UC1 red, CV_8UC3 BGR, CV_8UC4 RGBA / BGRA or CV_32FC1 red as
  // floats; row 0 becomes t = 0),
  // reusing the storage when size and format are unchanged; builds mipmaps when the
  // minification filter samples them.
  void Upload(const cv::Mat& image, const TextureParams& params);
  void Bind(int unit) const;
  bool empty() const { return id_ == 0; }

 private:
  GLuint id_ = 0;
  cv::Size size_;
  int type_ = -1;
  bool srgb_ = false;
};

}  // namespace handar
