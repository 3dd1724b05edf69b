#include "thermal/widget_layout.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "core/errors.h"

namespace handar {
namespace {

constexpr double kNumpadKeyMm = 25.0;

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw InputError(path + ": " + problem);
}

void RejectUnknownKeys(const nlohmann::json& object, const std::set<std::string>& known,
                       const std::string& path, const std::string& where) {
  for (const auto& item : object.items())
    if (!known.count(item.key())) Fail(path, where + "unknown key '" + item.key() + "'");
}

std::string StringField(const nlohmann::json& object, const char* key, const std::string& path,
                        const std::string& where, bool required) {
  if (!object.contains(key)) {
    if (required) Fail(path, where + "missing '" + key + "'");
    return {};
  }
  const auto& value = object.at(key);
  if (!value.is_string() || value.get<std::string>().empty())
    Fail(path, where + "'" + key + "' must be a non-empty string");
  return value.get<std::string>();
}

cv::Rect2d RectField(const nlohmann::json& object, const std::string& path,
                     const std::string& where) {
  if (!object.contains("rect_mm")) Fail(path, where + "missing 'rect_mm'");
  const auto& value = object.at("rect_mm");
  bool ok = value.is_array() && value.size() == 4;
  for (size_t i = 0; ok && i < 4; ++i)
    ok = value[i].is_number() && std::isfinite(value[i].get<double>());
  if (!ok) Fail(path, where + "'rect_mm' must be [x, y, width, height] in mm");
  cv::Rect2d rect(value[0].get<double>(), value[1].get<double>(), value[2].get<double>(),
                  value[3].get<double>());
  if (!(rect.width > 0 && rect.height > 0))
    Fail(path, where + "'rect_mm' width and height must be positive");
  return rect;
}

Widget ParseWidget(const nlohmann::json& item, size_t index, const std::string& path) {
  std::string where = "widgets[" + std::to_string(index) + "]: ";
  if (!item.is_object()) Fail(path, where + "must be an object");
  RejectUnknownKeys(item, {"id", "kind", "rect_mm", "label"}, path, where);
  Widget w;
  w.id = StringField(item, "id", path, where, true);
  where = "widget '" + w.id + "': ";
  w.kind = StringField(item, "kind", path, where, true);
  if (w.kind != "button" && w.kind != "slider")
    Fail(path, where + "kind '" + w.kind + "' is neither \"button\" nor \"slider\"");
  w.rect_mm = RectField(item, path, where);
  w.label = StringField(item, "label", path, where, false);
  if (w.label.empty()) w.label = w.id;
  return w;
}

// Overlaps would make a press ambiguous; shared edges are fine (HitTest is half-open).
void CheckDistinct(const std::vector<Widget>& widgets, const std::string& path) {
  for (size_t i = 0; i < widgets.size(); ++i)
    for (size_t j = 0; j < i; ++j) {
      if (widgets[i].id == widgets[j].id) Fail(path, "widget id '" + widgets[i].id + "' repeats");
      if ((widgets[i].rect_mm & widgets[j].rect_mm).area() > 0)
        Fail(path, "widgets '" + widgets[j].id + "' and '" + widgets[i].id + "' overlap");
    }
}

}  // namespace

WidgetLayout LoadWidgetLayout(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open the widget layout");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error; out_of_range for 1e999
    Fail(path, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!json.is_object()) Fail(path, "a widget layout must be a JSON object");
  RejectUnknownKeys(json, {"name", "widgets"}, path, "");
  WidgetLayout layout;
  layout.name = StringField(json, "name", path, "", false);
  if (!json.contains("widgets") || !json.at("widgets").is_array() || json.at("widgets").empty())
    Fail(path, "'widgets' must be a non-empty array");
  const auto& items = json.at("widgets");
  for (size_t i = 0; i < items.size(); ++i)
    layout.widgets.push_back(ParseWidget(items[i], i, path));
  CheckDistinct(layout.widgets, path);
  return layout;
}

std::string WidgetLayoutToJson(const WidgetLayout& layout) {
  nlohmann::ordered_json json;
  if (!layout.name.empty()) json["name"] = layout.name;
  json["widgets"] = nlohmann::ordered_json::array();
  for (const auto& w : layout.widgets) {
    nlohmann::ordered_json item;
    item["id"] = w.id;
    item["kind"] = w.kind;
    item["rect_mm"] = {w.rect_mm.x, w.rect_mm.y, w.rect_mm.width, w.rect_mm.height};
    item["label"] = w.label;
    json["widgets"].push_back(item);
  }
  return json.dump(2) + "\n";
}

WidgetLayout DefaultNumpad() {
  WidgetLayout layout;
  layout.name = "numpad";
  auto key = [&](const std::string& digit, int column, int row) {
    layout.widgets.push_back(
        {digit, "button",
         cv::Rect2d(column * kNumpadKeyMm, row * kNumpadKeyMm, kNumpadKeyMm, kNumpadKeyMm), digit});
  };
  for (int digit = 1; digit <= 9; ++digit)
    key(std::to_string(digit), (digit - 1) % 3, (digit - 1) / 3);
  key("0", 1, 3);
  return layout;
}

const Widget* HitTest(const WidgetLayout& layout, cv::Point2d surface_mm) {
  for (const auto& w : layout.widgets)
    if (w.rect_mm.contains(surface_mm)) return &w;
  return nullptr;
}

double SliderValue(const Widget& w, cv::Point2d surface_mm) {
  const cv::Rect2d& r = w.rect_mm;
  double value = r.width >= r.height ? (surface_mm.x - r.x) / r.width
                                     : (r.y + r.height - surface_mm.y) / r.height;
  return std::clamp(value, 0.0, 1.0);
}

}  // namespace handar
