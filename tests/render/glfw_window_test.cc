// The window backend draws with the same code as the off-screen one: a frame with a
// known background and a square, read back from a GLFW window, pixels checked; and
// multisampled, resolved into the window. ctest
// runs this under xvfb-run with HANDAR_REQUIRE_DISPLAY=1; without a display it is
// skipped. (It does not open an OSMesa context too: see render_context.h.)
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/errors.h"
#include "render/render_context.h"
#include "render/renderer.h"
#include "test_scenes.h"

namespace handar {
namespace {

// A 320x240 window for each test; skipped without a display (a failure under
// HANDAR_REQUIRE_DISPLAY).
class GlfwWindow : public ::testing::Test {
 protected:
  void SetUp() override {
    try {
      window = CreateGlfwContext({320, 240}, "handar test");
    } catch (const Error& e) {
      if (std::getenv("HANDAR_REQUIRE_DISPLAY")) FAIL() << e.what();
      GTEST_SKIP() << e.what();
    }
  }
  std::unique_ptr<RenderContext> window;
};

TEST_F(GlfwWindow, DrawsTheFrameInAWindow) {
  ASSERT_EQ(window->size(), cv::Size(320, 240));
  const cv::Mat background(240, 320, CV_8UC3, cv::Scalar(40, 90, 200));
  const GltfModel square =
      testing::SquareModel(0.1, testing::EmissiveMaterial({10, 10, 10}));  // saturates white
  const CameraIntrinsics camera{300, 300, 159.5, 119.5, 320, 240};

  Renderer renderer(window.get());
  renderer.SetCamera(camera, 0.05, 10);
  const auto gpu = renderer.Upload(square);
  cv::Mat frame;
  for (int i = 0; i < 2; ++i) {  // two frames: presenting leaves the context usable
    renderer.BeginFrame(background);
    renderer.DrawModel(*gpu, ModelPose(square), PoseMatrix({0, 0, 0}, {0, 0, 0.5}));
    renderer.EndFrame();
    renderer.ReadColor(&frame);
    window->Present();
  }
  EXPECT_EQ(frame.at<cv::Vec3b>(10, 10), cv::Vec3b(40, 90, 200));      // background
  EXPECT_EQ(frame.at<cv::Vec3b>(120, 160), cv::Vec3b(255, 255, 255));  // the square
  // The square spans 0.1 m at 0.5 m with f = 300: 60 px, centred on (159.5, 119.5).
  EXPECT_EQ(frame.at<cv::Vec3b>(120, 131), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(frame.at<cv::Vec3b>(120, 128), cv::Vec3b(40, 90, 200));
  EXPECT_TRUE(window->IsOpen());
}

// Multisampling in a window: the frame drawn into a multisampled framebuffer and resolved
// into the window's, so a turned square's edges blend into the background.
TEST_F(GlfwWindow, ResolvesMultisampledFramesIntoTheWindow) {
  const cv::Mat background(240, 320, CV_8UC3, cv::Scalar(40, 90, 200));
  const GltfModel square = testing::SquareModel(0.1, testing::EmissiveMaterial({10, 10, 10}));
  RendererOptions options;
  options.msaa_samples = 4;
  Renderer renderer(window.get(), options);
  ASSERT_EQ(renderer.msaa_samples(), 4);
  renderer.SetCamera({300, 300, 159.5, 119.5, 320, 240}, 0.05, 10);
  const auto gpu = renderer.Upload(square);
  renderer.BeginFrame(background);
  renderer.DrawModel(*gpu, ModelPose(square), PoseMatrix({0, 0, 0.5}, {0, 0, 0.5}));
  renderer.EndFrame();
  cv::Mat frame;
  renderer.ReadColor(&frame);
  window->Present();
  EXPECT_EQ(frame.at<cv::Vec3b>(10, 10), cv::Vec3b(40, 90, 200));
  EXPECT_EQ(frame.at<cv::Vec3b>(120, 160), cv::Vec3b(255, 255, 255));
  int mixed = 0;
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x) {
      const cv::Vec3b p = frame.at<cv::Vec3b>(y, x);
      if (p != cv::Vec3b(40, 90, 200) && p != cv::Vec3b(255, 255, 255)) ++mixed;
    }
  EXPECT_GT(mixed, 100);
}

}  // namespace
}  // namespace handar
