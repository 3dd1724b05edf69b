#include "render/overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace handar {
namespace {

constexpr int kFirstGlyph = 32, kLastGlyph = 126, kGlyphsPerRow = 16;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 1.0;
constexpr int kFontThickness = 2;

glm::vec4 Rgba(const cv::Scalar& bgr, float alpha) {
  return {bgr[2] / 255.0f, bgr[1] / 255.0f, bgr[0] / 255.0f, alpha};
}

}  // namespace

GlyphAtlas::GlyphAtlas() {
  int baseline = 0;
  const cv::Size box = cv::getTextSize("Mg|", kFont, kFontScale, kFontThickness, &baseline);
  const int pad = 2;
  const int cell_h = box.height + baseline + 2 * pad;
  int cell_w = 0;
  for (int c = kFirstGlyph; c <= kLastGlyph; ++c)
    cell_w = std::max(cell_w, cv::getTextSize(std::string(1, static_cast<char>(c)), kFont,
                                              kFontScale, kFontThickness, &baseline)
                                  .width);
  cell_w += 2 * pad;
  const int count = kLastGlyph - kFirstGlyph + 1;
  const int rows = (count + kGlyphsPerRow - 1) / kGlyphsPerRow;
  coverage_ = cv::Mat::zeros(rows * cell_h, kGlyphsPerRow * cell_w, CV_8UC1);
  ascent_ = static_cast<float>(pad + box.height);
  height_ = static_cast<float>(cell_h);
  for (int i = 0; i < count; ++i) {
    const std::string text(1, static_cast<char>(kFirstGlyph + i));
    const cv::Rect cell((i % kGlyphsPerRow) * cell_w, (i / kGlyphsPerRow) * cell_h, cell_w, cell_h);
    cv::putText(coverage_, text, cv::Point(cell.x + pad, cell.y + pad + box.height), kFont,
                kFontScale, cv::Scalar(255), kFontThickness, cv::LINE_AA);
    const int advance = cv::getTextSize(text, kFont, kFontScale, kFontThickness, &baseline).width;
    glyphs_.push_back({cell, static_cast<float>(advance)});
  }
}

const GlyphAtlas& GlyphAtlas::Default() {
  static const GlyphAtlas atlas;
  return atlas;
}

const GlyphAtlas::Glyph& GlyphAtlas::glyph(char c) const {
  const int i = c < kFirstGlyph || c > kLastGlyph ? '?' - kFirstGlyph : c - kFirstGlyph;
  return glyphs_[static_cast<size_t>(i)];
}

void Overlay::Clear() {
  vertices_.clear();
  widgets_.clear();
}

void Overlay::AddQuad(const glm::vec2 corners[4], const glm::vec2 uvs[4], const glm::vec4& color,
                      float style) {
  for (int k : {0, 1, 2, 0, 2, 3}) vertices_.push_back({corners[k], uvs[k], color, style});
}

void Overlay::AddPoint(const cv::Point2f& center, float radius, const cv::Scalar& color,
                       float alpha) {
  // The disc's quad is half a pixel larger so its anti-aliased rim is not clipped.
  const float r = radius + 0.5f, s = r / radius;
  const glm::vec2 c(center.x, center.y);
  const glm::vec2 corners[4] = {c + glm::vec2(-r, -r), c + glm::vec2(r, -r), c + glm::vec2(r, r),
                                c + glm::vec2(-r, r)};
  const glm::vec2 uvs[4] = {{-s, -s}, {s, -s}, {s, s}, {-s, s}};
  AddQuad(corners, uvs, Rgba(color, alpha), 1.0f);
}

void Overlay::AddPolyline(const std::vector<cv::Point2f>& points, bool closed, float thickness,
                          const cv::Scalar& color, float alpha) {
  const size_t n = points.size();
  const size_t segments = closed ? n : (n > 0 ? n - 1 : 0);
  const glm::vec2 uvs[4] = {};
  for (size_t i = 0; i < segments; ++i) {
    const glm::vec2 a(points[i].x, points[i].y), b(points[(i + 1) % n].x, points[(i + 1) % n].y);
    const float length = glm::length(b - a);
    if (length <= 0) continue;
    const glm::vec2 along = (b - a) / length * (0.5f * thickness);
    const glm::vec2 across(-along.y, along.x);
    // Segments are extended by half the thickness so joints leave no gaps.
    const glm::vec2 corners[4] = {a - along - across, b + along - across, b + along + across,
                                  a - along + across};
    AddQuad(corners, uvs, Rgba(color, alpha), 0.0f);
  }
}

void Overlay::AddText(const cv::Point2f& origin, std::string_view text, float height,
                      const cv::Scalar& color, float alpha) {
  const GlyphAtlas& atlas = GlyphAtlas::Default();
  const float scale = height / atlas.height();
  const cv::Size size = atlas.coverage().size();
  glm::vec2 pen(origin.x, origin.y - atlas.ascent() * scale);  // top of the cells
  for (char c : text) {
    const GlyphAtlas::Glyph& g = atlas.glyph(c);
    if (c != ' ') {
      const glm::vec2 extent(g.cell.width * scale, g.cell.height * scale);
      // Pixel centres are at integers: the cell's top-left corner sits half a pixel up-left.
      const glm::vec2 p = pen - glm::vec2(0.5f);
      const glm::vec2 corners[4] = {p, p + glm::vec2(extent.x, 0), p + extent,
                                    p + glm::vec2(0, extent.y)};
      const float u0 = static_cast<float>(g.cell.x) / size.width;
      const float u1 = static_cast<float>(g.cell.x + g.cell.width) / size.width;
      const float v0 = static_cast<float>(g.cell.y) / size.height;
      const float v1 = static_cast<float>(g.cell.y + g.cell.height) / size.height;
      const glm::vec2 uvs[4] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
      AddQuad(corners, uvs, Rgba(color, alpha), 2.0f);
    }
    pen.x += g.advance * scale;
  }
}

void Overlay::AddAxes(const CameraIntrinsics& camera, const cv::Vec3d& rvec, const cv::Vec3d& tvec,
                      float length, float thickness) {
  const std::vector<cv::Point3f> ends = {{0, 0, 0}, {length, 0, 0}, {0, length, 0}, {0, 0, length}};
  const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  std::vector<cv::Point2f> image;
  cv::projectPoints(ends, rvec, tvec, k, cv::noArray(), image);
  const cv::Scalar colors[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
  for (int axis = 0; axis < 3; ++axis)
    AddPolyline({image[0], image[static_cast<size_t>(axis) + 1]}, false, thickness, colors[axis]);
}

void Overlay::AddWidget(const OverlayWidget& widget) { widgets_.push_back(widget); }

cv::Mat RenderWidgetFace(const OverlayWidget& widget, int width) {
  const int height = std::max(1, static_cast<int>(std::lround(width * widget.size.height /
                                                              std::max(widget.size.width, 1e-6f))));
  cv::Mat face(height, width, CV_8UC3, widget.background);
  int baseline = 0;
  const double scale = 0.6 * height / 30.0;
  const int thickness = std::max(1, height / 20);
  const cv::Size text = cv::getTextSize(widget.text, kFont, scale, thickness, &baseline);
  cv::putText(face, widget.text, cv::Point((width - text.width) / 2, (height + text.height) / 2),
              kFont, scale, widget.text_color, thickness, cv::LINE_AA);
  cv::Mat rgba;
  cv::cvtColor(face, rgba, cv::COLOR_BGR2RGBA);
  return rgba;
}

}  // namespace handar
