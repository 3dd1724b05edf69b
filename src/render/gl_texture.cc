#include "render/gl_texture.h"

#include "core/errors.h"

namespace handar {

GlTexture::~GlTexture() {
  if (id_) gl::DeleteTextures(1, &id_);
}

void GlTexture::Upload(const cv::Mat& image, const TextureParams& params) {
  const bool real = image.type() == CV_32FC1;
  if (image.empty() ||
      (!real && (image.depth() != CV_8U || image.channels() == 2 || image.channels() > 4)))
    throw RuntimeFailure("render: textures must be 8-bit grey, BGR or RGBA images or 32-bit floats");
  const cv::Mat pixels = image.isContinuous() ? image : image.clone();
  static const GLenum kFormats[] = {0, GL_RED, 0, GL_BGR, GL_RGBA};
  const GLenum format =
      params.bgra && pixels.channels() == 4 ? GL_BGRA : kFormats[pixels.channels()];
  const GLenum type = real ? GL_FLOAT : GL_UNSIGNED_BYTE;
  if (!id_) gl::GenTextures(1, &id_);
  gl::BindTexture(GL_TEXTURE_2D, id_);
  gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (pixels.size() == size_ && pixels.type() == type_ && params.srgb == srgb_) {
    gl::TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, pixels.cols, pixels.rows, format, type,
                      pixels.data);
  } else {
    const GLint internal = real                    ? GL_R32F
                           : pixels.channels() == 1 ? GL_R8
                           : params.srgb ? (pixels.channels() == 4 ? GL_SRGB8_ALPHA8 : GL_SRGB8)
                                         : (pixels.channels() == 4 ? GL_RGBA8 : GL_RGB8);
    gl::TexImage2D(GL_TEXTURE_2D, 0, internal, pixels.cols, pixels.rows, 0, format, type,
                   pixels.data);
    size_ = pixels.size();
    type_ = pixels.type();
    srgb_ = params.srgb;
  }
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, params.wrap_s);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, params.wrap_t);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, params.mag_filter);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, params.min_filter);
  const bool mipmapped = params.min_filter != GL_LINEAR && params.min_filter != GL_NEAREST;
  if (mipmapped) gl::GenerateMipmap(GL_TEXTURE_2D);
  gl::CheckError("uploading a texture");
}

void GlTexture::Bind(int unit) const {
  gl::ActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
  gl::BindTexture(GL_TEXTURE_2D, id_);
}

}  // namespace handar
