#include "thermal/contrast_components.h"

#include <algorithm>
#include <cmath>

#include "core/image_buffer.h"

namespace handar {

void ContrastComponents::Label(const cv::Mat& contrast, float threshold,
                               std::vector<ContrastComponent>* components) {
  CV_Assert(contrast.type() == CV_32F);
  labels_.create(contrast.size(), CV_32S);
  SetZero(&labels_);
  stack_.reserve(3 * contrast.total());
  components->clear();
  const int w = contrast.cols, h = contrast.rows;
  const float* c = contrast.ptr<float>(0);
  int* labels = labels_.ptr<int>(0);
  CV_Assert(contrast.isContinuous() && labels_.isContinuous());
  for (int sy = 0; sy < h; ++sy) {
    const float* row = c + static_cast<size_t>(sy) * w;
    for (int sx = 0; sx < w; ++sx) {
      const float v = row[sx];
      if (!(v > threshold) && !(v < -threshold)) continue;
      const int start = sy * w + sx;
      if (labels[start] != 0) continue;
      const int sign = v > threshold ? 1 : -1;
      const float s = static_cast<float>(sign);
      ContrastComponent comp;
      comp.label = static_cast<int>(components->size()) + 1;
      comp.sign = sign;
      int x0 = w, y0 = h, x1 = -1, y1 = -1;
      int area = 0;
      float peak = 0;
      // The stack holds pixel indices; x and y of a popped pixel are found without a
      // division by keeping them next to it.
      stack_.clear();
      stack_.push_back(start);
      stack_.push_back(sx);
      stack_.push_back(sy);
      labels[start] = comp.label;
      while (!stack_.empty()) {
        const int y = stack_.back();
        stack_.pop_back();
        const int x = stack_.back();
        stack_.pop_back();
        const int i = stack_.back();
        stack_.pop_back();
        ++area;
        peak = std::max(peak, s * c[i]);
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        const int ya = y > 0 ? -1 : 0, yb = y < h - 1 ? 1 : 0;
        const int xa = x > 0 ? -1 : 0, xb = x < w - 1 ? 1 : 0;
        for (int dy = ya; dy <= yb; ++dy)
          for (int dx = xa; dx <= xb; ++dx) {
            const int j = i + dy * w + dx;
            if (labels[j] == 0 && s * c[j] > threshold) {
              labels[j] = comp.label;
              stack_.push_back(j);
              stack_.push_back(x + dx);
              stack_.push_back(y + dy);
            }
          }
      }
      comp.area = area;
      comp.peak = peak;
      comp.bbox = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
      components->push_back(comp);
    }
  }
}

ComponentShape ContrastComponents::Shape(const cv::Mat& contrast,
                                         const ContrastComponent& component) const {
  const float half = component.peak / 2;
  double sw = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  ComponentShape shape;
  for (int y = component.bbox.y; y < component.bbox.y + component.bbox.height; ++y) {
    const float* c = contrast.ptr<float>(y);
    const int* l = labels_.ptr<int>(y);
    for (int x = component.bbox.x; x < component.bbox.x + component.bbox.width; ++x) {
      if (l[x] != component.label) continue;
      const float value = component.sign * c[x];
      if (value < half) continue;
      ++shape.half_peak_area;
      const double weight = value - half + 1e-3;
      sw += weight, sx += weight * x, sy += weight * y;
      sxx += weight * x * x, syy += weight * y * y, sxy += weight * x * y;
    }
  }
  if (sw <= 0) return shape;
  const double mx = sx / sw, my = sy / sw;
  shape.centroid = cv::Point2f(static_cast<float>(mx), static_cast<float>(my));
  const double a = sxx / sw - mx * mx, b = sxy / sw - mx * my, d = syy / sw - my * my;
  const double root = std::sqrt(std::max(0.0, (a - d) * (a - d) / 4 + b * b));
  const double large = (a + d) / 2 + root, small = (a + d) / 2 - root;
  shape.inertia_ratio = large > 1e-9 ? std::max(0.0, small) / large : 1.0;
  return shape;
}

}  // namespace handar
