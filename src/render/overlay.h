// Debug and HUD drawing in image pixels over the rendered frame: points, polylines,
// text labels and pose axes (fingertips, contours, status), and flat 3D quads with a
// text face (widgets on a tracked surface). Built on the CPU as triangles; the
// renderer draws them in one pass. Coordinates follow OpenCV: x right, y down, pixel
// centres at integers; colours are BGR 0-255 as cv::Scalar, with alpha in [0, 1].
#pragma once

#include <glm/glm.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "render/camera.h"

namespace handar {

// Glyphs of printable ASCII rasterised once with cv::putText (Hershey simplex) into
// one coverage image, with each glyph's cell and advance.
class GlyphAtlas {
 public:
  static const GlyphAtlas& Default();

  struct Glyph {
    cv::Rect cell;  // in the atlas
    float advance;  // pen advance at the atlas' scale, pixels
  };
  const cv::Mat& coverage() const { return coverage_; }  // CV_8UC1
  const Glyph& glyph(char c) const;
  float ascent() const { return ascent_; }  // baseline to cell top, atlas pixels
  float height() const { return height_; }  // cell height, atlas pixels

 private:
  GlyphAtlas();
  cv::Mat coverage_;
  std::vector<Glyph> glyphs_;
  float ascent_ = 0, height_ = 0;
};

struct OverlayVertex {
  glm::vec2 position;  // image pixels
  glm::vec2 uv;
  glm::vec4 color;  // RGBA in [0, 1]
  float style;      // 0 solid, 1 disc, 2 glyph
};

// A flat quad in 3D: its centre at `pose` (quad frame to OpenCV camera; quad x right,
// y down, face toward -z of the quad frame), `size` in model units, a text face.
struct OverlayWidget {
  cv::Vec3d rvec, tvec;
  cv::Size2f size{0.05f, 0.02f};
  std::string text;
  cv::Scalar background{60, 60, 60}, text_color{255, 255, 255};
  float alpha = 0.85f;
};

class Overlay {
 public:
  void Clear();
  void AddPoint(const cv::Point2f& center, float radius, const cv::Scalar& color,
                float alpha = 1.0f);
  void AddPolyline(const std::vector<cv::Point2f>& points, bool closed, float thickness,
                   const cv::Scalar& color, float alpha = 1.0f);
  // `origin` is the left end of the baseline, as for cv::putText; `height` the cell
  // height in pixels.
  void AddText(const cv::Point2f& origin, std::string_view text, float height,
               const cv::Scalar& color, float alpha = 1.0f);
  // The x (red), y (green), z (blue) axes of a pose, projected with cv::projectPoints.
  void AddAxes(const CameraIntrinsics& camera, const cv::Vec3d& rvec, const cv::Vec3d& tvec,
               float length, float thickness);
  void AddWidget(const OverlayWidget& widget);

  const std::vector<OverlayVertex>& vertices() const { return vertices_; }
  const std::vector<OverlayWidget>& widgets() const { return widgets_; }

 private:
  void AddQuad(const glm::vec2 corners[4], const glm::vec2 uvs[4], const glm::vec4& color,
               float style);

  std::vector<OverlayVertex> vertices_;  // triangle list
  std::vector<OverlayWidget> widgets_;
};

// The face of a widget: its background with the text centred, RGBA8, `width` pixels
// wide and the widget's aspect.
cv::Mat RenderWidgetFace(const OverlayWidget& widget, int width);

}  // namespace handar
