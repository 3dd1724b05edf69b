#include "vision/outer_contours.h"

#include <algorithm>
#include <cstdint>

namespace handar {
namespace {

// Marks of a traced border pixel: a pixel whose right neighbour is background when the
// border passes it (a right edge) is kRightEdge, any other kTraced. A new outer border
// starts at a 0 -> 1 step of a row unless the last mark to its left on that row is
// kTraced: then the step lies inside a region already traced (in a hole of it).
constexpr int8_t kTraced = 2;
constexpr int8_t kRightEdge = static_cast<int8_t>(2 | -128);

// The eight neighbours counter-clockwise on screen from the right one: x and y steps.
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, -1, -1, -1, 0, 1, 1, 1};

}  // namespace

void OuterContours::Trace(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  const int rows = mask.rows, cols = mask.cols;
  marks_.create(rows + 2, cols + 2, CV_8SC1);
  const size_t width = static_cast<size_t>(cols) + 2;
  int8_t* top = marks_.ptr<int8_t>(0);
  std::fill(top, top + width, 0);
  int8_t* bottom = marks_.ptr<int8_t>(rows + 1);
  std::fill(bottom, bottom + width, 0);
  for (int y = 0; y < rows; ++y) {
    const uint8_t* in = mask.ptr<uint8_t>(y);
    int8_t* out = marks_.ptr<int8_t>(y + 1);
    out[0] = out[cols + 1] = 0;
    for (int x = 0; x < cols; ++x) out[x + 1] = in[x] != 0;
  }
  count_ = 0;
  for (int y = 1; y <= rows; ++y) {
    const int8_t* row = marks_.ptr<int8_t>(y);
    int8_t last_mark = 0;
    for (int x = 1; x <= cols; ++x) {
      const int8_t p = row[x];
      if (p == 1 && row[x - 1] == 0 && last_mark <= 0) {
        if (count_ == static_cast<int>(contours_.size())) contours_.emplace_back();
        Follow(x, y, &contours_[count_++]);
      }
      if (row[x] != 0 && row[x] != 1) last_mark = row[x];
    }
  }
  // findContours lists the outer contours last found first.
  std::reverse(contours_.begin(), contours_.begin() + count_);
}

void OuterContours::Follow(int x0, int y0, std::vector<cv::Point>* points) {
  // The border of the region through (x0, y0), a pixel with background to its left,
  // followed with the region on the left-hand side (image coordinates, y down) until the
  // first step is about to repeat; points are in mask coordinates (the border is 1 px).
  points->clear();
  const ptrdiff_t step = static_cast<ptrdiff_t>(marks_.step1());
  ptrdiff_t delta[16];
  for (int s = 0; s < 8; ++s) delta[s] = delta[s + 8] = kDx[s] + kDy[s] * step;
  int8_t* const start = marks_.ptr<int8_t>(y0) + x0;
  // The first neighbour clockwise from the left one (which is background).
  int s = 4;
  int8_t* first = nullptr;
  do {
    s = (s - 1) & 7;
    first = start + delta[s];
  } while (*first == 0 && s != 4);
  cv::Point at(x0 - 1, y0 - 1);
  if (s == 4) {  // a single pixel
    *start = kRightEdge;
    points->push_back(at);
    return;
  }
  int8_t* current = start;
  for (;;) {
    // The next neighbour counter-clockwise after the one we came from.
    const int came_from = s;
    int8_t* next = nullptr;
    while (s < 15) {
      next = current + delta[++s];
      if (*next != 0) break;
    }
    s &= 7;
    if (static_cast<unsigned>(s - 1) < static_cast<unsigned>(came_from))
      *current = kRightEdge;  // the search passed the right neighbour: background there
    else if (*current == 1)
      *current = kTraced;
    points->push_back(at);
    at.x += kDx[s];
    at.y += kDy[s];
    if (next == start && current == first) break;
    current = next;
    s = (s + 4) & 7;
  }
}

}  // namespace handar
