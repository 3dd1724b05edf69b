// Widgets placed on a touched surface (Kurz, Thermal Touch, 5.2.2 and 6): buttons and
// sliders given as rectangles in surface millimetres, read from a JSON layout file, and the
// paper's number pad of ten 25 mm keys without spacing as the default. A touch mapped into
// the surface (thermal/surface_mapper.h) is hit-tested against the layout.
#pragma once

#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

namespace handar {

struct Widget {
  std::string id;      // unique within a layout; the "widget" of a press event
  std::string kind;    // "button" or "slider"
  cv::Rect2d rect_mm;  // in surface millimetres: x right, y down from the layout's origin
  std::string label;   // what is drawn on it (defaults to the id)
};

struct WidgetLayout {
  std::string name;
  std::vector<Widget> widgets;
};

// Reads a layout file (format in docs/thermal-touch.md, "Widgets"). A file that is missing, not JSON,
// has unknown keys, a widget without id, an unknown kind, an empty or non-finite rectangle,
// repeated ids or overlapping widgets is an InputError naming the file and the problem.
WidgetLayout LoadWidgetLayout(const std::string& path);

// The layout as JSON text in the file format (LoadWidgetLayout reads it back unchanged).
std::string WidgetLayoutToJson(const WidgetLayout& layout);

// The numpad of the paper's 5.2.2: keys 1-9 in three rows of a phone keypad with 0 below
// 8, each 25x25 mm with no gap, origin at the top-left corner of key 1 (75 x 100 mm).
WidgetLayout DefaultNumpad();

// The widget whose rectangle holds the point (edges: left/top inside, right/bottom outside,
// so keys that share an edge never both claim a point); nullptr when none does.
const Widget* HitTest(const WidgetLayout& layout, cv::Point2d surface_mm);

// Position along the widget's long side in [0, 1] (clamped): left to right for a wide
// widget, bottom to top for a tall one (a square counts as wide).
double SliderValue(const Widget& w, cv::Point2d surface_mm);

}  // namespace handar
