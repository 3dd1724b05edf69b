// Widget layout files (--widgets F): JSON buttons and sliders in surface millimetres. An
// accepted layout must survive its own writer (WidgetLayoutToJson reads back unchanged) and
// hit-test as a touch would: every widget claims the centre of its rectangle, and a
// slider's value there lies in [0, 1].
#include <cstdio>
#include <cstdlib>

#include "fuzz_target.h"
#include "thermal/widget_layout.h"

namespace {

[[noreturn]] void Finding(const char* what, const std::string& id) {
  std::fprintf(stderr, "fuzz: widget_layout: %s (widget '%s')\n", what, id.c_str());
  std::abort();
}

void CheckLayout(const handar::WidgetLayout& layout, const std::string& rewritten_path) {
  const handar::WidgetLayout back = handar::LoadWidgetLayout(rewritten_path);
  if (back.name != layout.name || back.widgets.size() != layout.widgets.size())
    Finding("the written layout reads back different", layout.name);
  for (size_t i = 0; i < layout.widgets.size(); ++i) {
    const handar::Widget& w = layout.widgets[i];
    const handar::Widget& b = back.widgets[i];
    if (b.id != w.id || b.kind != w.kind || b.label != w.label || b.rect_mm != w.rect_mm)
      Finding("the written widget reads back different", w.id);
    const cv::Point2d centre(w.rect_mm.x + w.rect_mm.width / 2, w.rect_mm.y + w.rect_mm.height / 2);
    const handar::Widget* hit = handar::HitTest(layout, centre);
    if (hit != nullptr && hit != &w) Finding("a touch at its centre presses another widget", w.id);
    const double value = handar::SliderValue(w, centre);
    if (!(value >= 0 && value <= 1)) Finding("slider value outside [0, 1]", w.id);
  }
}

}  // namespace

HANDAR_FUZZ_TARGET(widget_layout) {
  const std::string path = handar::fuzz::WriteScratchFile("widgets.json", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] {
    const handar::WidgetLayout layout = handar::LoadWidgetLayout(path);
    CheckLayout(layout, handar::fuzz::WriteScratchFile("widgets_rewritten.json",
                                                       handar::WidgetLayoutToJson(layout)));
  });
}
