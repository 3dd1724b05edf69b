// The renderer's frame: the background copied pixel-exactly, overlays and widgets
// drawn where asked, shader files missing or broken reported as InputErrors naming
// the file, and the scene description parsed with errors naming the key.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/paths.h"
#include "render/scene_description.h"
#include "render/snapshots.h"
#include "test_scenes.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

std::string ShaderCopy(const std::string& name, const std::string& broken_file) {
  const fs::path dir = fs::temp_directory_path() / ("handar_shaders_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(DataPath("shaders")))
    fs::copy_file(entry.path(), dir / entry.path().filename());
  if (!broken_file.empty())
    std::ofstream(dir / broken_file) << "#version 330 core\nvoid main() { oops }\n";
  return dir.string();
}

void ExpectRendererError(const std::string& shader_dir, const std::string& needle) {
  const std::unique_ptr<RenderContext> context = CreateOsmesaContext({64, 64});
  try {
    Renderer renderer(context.get(), {shader_dir});
    ADD_FAILURE() << "the renderer was built";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Renderer, MissingShaderFileIsAnInputErrorNamingIt) {
  const std::string dir = ShaderCopy("missing", "");
  fs::remove(fs::path(dir) / "pbr.frag");
  ExpectRendererError(dir, dir + "/pbr.frag");
}

TEST(Renderer, ShaderCompileErrorNamesTheFileAndQuotesTheLog) {
  const std::string dir = ShaderCopy("broken", "overlay.frag");
  ExpectRendererError(dir, "overlay.frag does not compile: ");
}

TEST(Renderer, BackgroundIsCopiedExactly) {
  testing::Offscreen offscreen({640, 480});
  const cv::Mat photo = cv::imread(DataPath("assets/backgrounds/home.jpg"));
  ASSERT_FALSE(photo.empty());
  cv::Mat background;
  cv::resize(photo, background, {640, 480});
  offscreen.renderer->BeginFrame(background);
  offscreen.renderer->EndFrame();
  cv::Mat frame;
  offscreen.renderer->ReadColor(&frame);
  EXPECT_EQ(cv::norm(frame, background, cv::NORM_INF), 0);
  EXPECT_THROW(offscreen.renderer->BeginFrame(cv::Mat(480, 640, CV_8UC1)), Error);
}

TEST(Renderer, OverlaysDrawTextLinesAndWidgets) {
  testing::Offscreen offscreen({320, 240});
  const CameraIntrinsics camera{300, 300, 159.5, 119.5, 320, 240};
  offscreen.renderer->SetCamera(camera, 0.05, 10);
  Overlay overlay;
  overlay.AddText({10, 40}, "OK 42", 24, cv::Scalar(255, 255, 255));
  overlay.AddPolyline({{10, 200}, {150, 200}}, false, 3, cv::Scalar(0, 255, 0));
  OverlayWidget widget;
  widget.tvec = {0.1, 0, 0.5};
  widget.size = {0.1f, 0.05f};
  widget.text = "GO";
  widget.background = cv::Scalar(0, 0, 200);
  widget.alpha = 1;
  overlay.AddWidget(widget);
  offscreen.renderer->BeginFrame(cv::Mat());
  offscreen.renderer->DrawOverlay(overlay);
  offscreen.renderer->EndFrame();
  cv::Mat frame, grey;
  offscreen.renderer->ReadColor(&frame);
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  // Text: bright pixels inside the label's box and none far right of it.
  EXPECT_GT(cv::countNonZero(grey(cv::Rect(10, 18, 70, 24)) > 128), 40);
  EXPECT_EQ(cv::countNonZero(grey(cv::Rect(100, 10, 40, 40)) > 0), 0);
  // Line: 3 px thick around y = 200.
  EXPECT_EQ(frame.at<cv::Vec3b>(200, 80), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(frame.at<cv::Vec3b>(203, 80), cv::Vec3b(0, 0, 0));
  // Widget: a red quad centred at the projection of (0.1, 0, 0.5): x = 219.5.
  EXPECT_EQ(frame.at<cv::Vec3b>(105, 200)[2], 200);
  EXPECT_EQ(frame.at<cv::Vec3b>(105, 260)[2], 0);  // beyond its half width of 30 px
}

TEST(Renderer, ScenesFileErrorsNameTheKey) {
  const auto parse = [](const std::string& text) {
    return ParseScenes(nlohmann::json::parse(text), "scenes.json");
  };
  try {
    parse(R"([{"name":"a","size":[64,64],"intrinsics":{"fx":50,"fy":50,"cx":31.5,"cy":31.5},
               "models":[{"file":"x.glb","rvec":[0,0]}]}])");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scenes[0].models[0].rvec"), std::string::npos)
        << e.what();
  }
  try {  // a typo is not silently a default
    parse(R"([{"name":"a","size":[64,64],"intrinsics":{"fx":50,"fy":50,"cx":31.5,"cy":31.5},
               "models":[{"file":"x.glb","tvex":[0,0,1]}]}])");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scenes[0].models[0] has an unknown key \"tvex\""),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse(R"([{"name":"bad/name","size":[64,64],"intrinsics":{}}])"), Error);
  EXPECT_THROW(parse("[]"), Error);
}

TEST(Renderer, SnapshotComparisonAndReport) {
  const fs::path dir = fs::temp_directory_path() / "handar_snapshot_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scenes.json") << R"({"scenes":[{"name":"square","size":[64,48],
      "intrinsics":{"fx":60,"fy":60,"cx":31.5,"cy":23.5},
      "background":"assets/backgrounds/home.jpg",
      "models":[{"file":"assets/models/panels.glb","rvec":[3.14159,0,0],"tvec":[0,0,0.4]}]}]})";
  SnapshotOptions options;
  options.scenes_file = (dir / "scenes.json").string();
  options.report_dir = (dir / "report").string();
  SnapshotReport report = RunSnapshots(options);
  ASSERT_EQ(report.results.size(), 1u);
  EXPECT_FALSE(report.all_passed());  // no golden yet
  EXPECT_NE(report.results[0].problem.find("--update"), std::string::npos);
  options.update = true;
  EXPECT_TRUE(RunSnapshots(options).all_passed());
  options.update = false;
  EXPECT_TRUE(RunSnapshots(options).all_passed());
  // A golden that differs fails and leaves actual, expected and diff in the report.
  cv::Mat golden = cv::imread((dir / "square.png").string());
  cv::rectangle(golden, cv::Rect(0, 0, 20, 20), cv::Scalar(255, 0, 255), -1);
  cv::imwrite((dir / "square.png").string(), golden);
  report = RunSnapshots(options);
  EXPECT_FALSE(report.all_passed());
  EXPECT_GT(report.results[0].max_pixel_error, 200);
  for (const char* file :
       {"square.actual.png", "square.expected.png", "square.diff.png", "summary.txt"})
    EXPECT_TRUE(fs::exists(dir / "report" / file)) << file;
}

}  // namespace
}  // namespace handar
