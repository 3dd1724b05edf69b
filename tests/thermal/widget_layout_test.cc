// Widget layouts: the bundled numpad file equals the built-in one, hit tests at key centres,
// shared edges and outside, slider values along the long side, and every malformed file a
// clear InputError that names the file and the problem.
#include "thermal/widget_layout.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/paths.h"

namespace handar {
namespace {

std::string WriteLayout(const std::string& name, const std::string& text) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "handar_widget_test";
  std::filesystem::create_directories(dir);
  std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// The message of the InputError LoadWidgetLayout throws for `text` (empty if none).
std::string LoadError(const std::string& name, const std::string& text) {
  std::string path = WriteLayout(name, text);
  try {
    LoadWidgetLayout(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.what();
  }
  return {};
}

TEST(WidgetLayout, DefaultNumpadIsTheTenDigitsOfAPhoneKeypadIn25MmKeys) {
  WidgetLayout pad = DefaultNumpad();
  ASSERT_EQ(pad.widgets.size(), 10u);
  const char* rows[4][3] = {{"1", "2", "3"}, {"4", "5", "6"}, {"7", "8", "9"}, {"", "0", ""}};
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 3; ++column) {
      cv::Point2d centre(12.5 + 25 * column, 12.5 + 25 * row);
      const Widget* key = HitTest(pad, centre);
      if (*rows[row][column] == '\0') {
        EXPECT_EQ(key, nullptr) << row << "," << column;
        continue;
      }
      ASSERT_NE(key, nullptr) << row << "," << column;
      EXPECT_EQ(key->id, rows[row][column]);
      EXPECT_EQ(key->kind, "button");
      EXPECT_EQ(key->rect_mm, cv::Rect2d(25 * column, 25 * row, 25, 25));
    }
}

TEST(WidgetLayout, SharedEdgesBelongToTheRightAndLowerKey) {
  WidgetLayout pad = DefaultNumpad();
  EXPECT_EQ(HitTest(pad, {25.0, 10})->id, "2");  // edge between 1 and 2
  EXPECT_EQ(HitTest(pad, {10, 25.0})->id, "4");  // edge between 1 and 4
  EXPECT_EQ(HitTest(pad, {0, 0})->id, "1");
  EXPECT_EQ(HitTest(pad, {75.0, 10}), nullptr);  // right edge of the pad
  EXPECT_EQ(HitTest(pad, {-0.01, 10}), nullptr);
  EXPECT_EQ(HitTest(pad, {37.5, 100.0}), nullptr);
  EXPECT_EQ(HitTest(pad, {37.5, 99.99})->id, "0");
}

TEST(WidgetLayout, BundledNumpadFileEqualsTheDefault) {
  WidgetLayout file = LoadWidgetLayout(DataPath("assets/widgets/numpad.json"));
  WidgetLayout pad = DefaultNumpad();
  EXPECT_EQ(file.name, pad.name);
  ASSERT_EQ(file.widgets.size(), pad.widgets.size());
  for (size_t i = 0; i < pad.widgets.size(); ++i) {
    EXPECT_EQ(file.widgets[i].id, pad.widgets[i].id);
    EXPECT_EQ(file.widgets[i].kind, pad.widgets[i].kind);
    EXPECT_EQ(file.widgets[i].rect_mm, pad.widgets[i].rect_mm);
    EXPECT_EQ(file.widgets[i].label, pad.widgets[i].label);
  }
}

TEST(WidgetLayout, WrittenJsonReadsBackAndLabelDefaultsToId) {
  WidgetLayout layout{
      "mixer",
      {{"ok", "button", {0, 0, 30, 20}, "OK"}, {"volume", "slider", {0, 30, 100, 15}, "Volume"}}};
  WidgetLayout back = LoadWidgetLayout(WriteLayout("mixer.json", WidgetLayoutToJson(layout)));
  ASSERT_EQ(back.widgets.size(), 2u);
  EXPECT_EQ(back.name, "mixer");
  EXPECT_EQ(back.widgets[1].kind, "slider");
  EXPECT_EQ(back.widgets[1].rect_mm, cv::Rect2d(0, 30, 100, 15));
  EXPECT_EQ(back.widgets[0].label, "OK");
  WidgetLayout plain = LoadWidgetLayout(WriteLayout(
      "plain.json", R"({"widgets":[{"id":"go","kind":"button","rect_mm":[1,2,3,4]}]})"));
  EXPECT_EQ(plain.widgets[0].label, "go");
  EXPECT_EQ(plain.name, "");
}

TEST(WidgetLayout, SliderValueRunsAlongTheLongSide) {
  Widget wide{"v", "slider", {10, 50, 100, 20}, "v"};
  EXPECT_DOUBLE_EQ(SliderValue(wide, {10, 60}), 0.0);
  EXPECT_DOUBLE_EQ(SliderValue(wide, {35, 55}), 0.25);
  EXPECT_DOUBLE_EQ(SliderValue(wide, {110, 70}), 1.0);
  EXPECT_DOUBLE_EQ(SliderValue(wide, {200, 60}), 1.0);  // clamped
  EXPECT_DOUBLE_EQ(SliderValue(wide, {0, 60}), 0.0);
  Widget tall{"t", "slider", {0, 0, 10, 80}, "t"};  // bottom is 0, top is 1
  EXPECT_DOUBLE_EQ(SliderValue(tall, {5, 80}), 0.0);
  EXPECT_DOUBLE_EQ(SliderValue(tall, {5, 20}), 0.75);
  EXPECT_DOUBLE_EQ(SliderValue(tall, {5, 0}), 1.0);
}

TEST(WidgetLayout, MalformedFilesAreInputErrorsNamingTheProblem) {
  const std::string button = R"({"id":"a","kind":"button","rect_mm":[0,0,10,10]})";
  struct Case {
    const char* name;
    std::string text;
    const char* problem;
  } cases[] = {
      {"notjson.json", "{\"widgets\": [", "not valid JSON"},
      // Found by fuzzing: a number past a double's range escaped as nlohmann's out_of_range.
      {"overflow.json", R"({"widgets":[{"id":"a","kind":"button","rect_mm":[1e999,0,1,1]}]})",
       "number overflow"},
      {"array.json", "[]", "must be a JSON object"},
      {"nowidgets.json", R"({"name":"x"})", "'widgets' must be a non-empty array"},
      {"empty.json", R"({"widgets":[]})", "'widgets' must be a non-empty array"},
      {"unknown.json", R"({"widgets":[)" + button + R"(],"colour":1})", "unknown key 'colour'"},
      {"noid.json", R"({"widgets":[{"kind":"button","rect_mm":[0,0,1,1]}]})", "missing 'id'"},
      {"kind.json", R"({"widgets":[{"id":"a","kind":"knob","rect_mm":[0,0,1,1]}]})", "kind 'knob'"},
      {"rect3.json", R"({"widgets":[{"id":"a","kind":"button","rect_mm":[0,0,1]}]})",
       "'rect_mm' must be [x, y, width, height]"},
      {"rectneg.json", R"({"widgets":[{"id":"a","kind":"button","rect_mm":[0,0,-1,5]}]})",
       "width and height must be positive"},
      {"rectstr.json", R"({"widgets":[{"id":"a","kind":"button","rect_mm":[0,"0",1,5]}]})",
       "'rect_mm' must be"},
      {"repeat.json", R"({"widgets":[)" + button + "," + button + "]}", "id 'a' repeats"},
      {"overlap.json",
       R"({"widgets":[)" + button + R"(,{"id":"b","kind":"slider","rect_mm":[5,5,10,10]}]})",
       "'a' and 'b' overlap"},
      {"label.json", R"({"widgets":[{"id":"a","kind":"button","rect_mm":[0,0,1,1],"label":3}]})",
       "'label' must be a non-empty string"},
  };
  for (const auto& c : cases) {
    std::string message = LoadError(c.name, c.text);
    EXPECT_NE(message.find(c.problem), std::string::npos) << c.name << ": " << message;
  }
  try {
    LoadWidgetLayout("/nonexistent/layout.json");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/layout.json"), std::string::npos);
  }
}

TEST(WidgetLayout, TouchingEdgesAreNotAnOverlap) {
  WidgetLayout layout =
      LoadWidgetLayout(WriteLayout("edges.json",
                                   R"({"widgets":[{"id":"a","kind":"button","rect_mm":[0,0,10,10]},
                     {"id":"b","kind":"button","rect_mm":[10,0,10,10]}]})"));
  EXPECT_EQ(layout.widgets.size(), 2u);
}

}  // namespace
}  // namespace handar
