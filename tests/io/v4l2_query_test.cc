// The V4L2 layer's reading of a device against scripted fakes: capabilities, formats,
// sizes and rates, and the choice of a capture mode.
#include "io/v4l2_query.h"

#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/imgcodecs.hpp>

#include "core/errors.h"
#include "fake_v4l2_device.h"
#include "io/camera_source.h"
#include "io/capture_params.h"
#include "io/frame_convert.h"
#include "io/latest_frame_source.h"
#include "io/v4l2_stream.h"

namespace handar {
namespace {

using testing::Device;
using testing::Direct;
using testing::ErrorOf;
using testing::FakeCamera;
using testing::FakeV4l2Device;
using testing::GreyYuyv;
using Bytes = std::vector<uint8_t>;

TEST(V4l2Query, ListsFormatsSizesAndRates) {
  auto camera = testing::UvcWebcam();
  FakeV4l2Device device(camera);
  const DeviceInfo info = QueryDevice(device);
  EXPECT_EQ(info.driver, "uvcvideo");
  EXPECT_EQ(info.card, "USB Webcam");
  EXPECT_TRUE(info.capture);
  EXPECT_TRUE(info.streaming);
  EXPECT_TRUE(info.sets_frame_rate);
  ASSERT_EQ(info.formats.size(), 3u);
  EXPECT_EQ(FourccToString(info.formats[0].fourcc), "YUYV");
  EXPECT_EQ(FourccToString(info.formats[1].fourcc), "MJPG");
  EXPECT_TRUE(info.formats[1].compressed);
  ASSERT_EQ(info.formats[0].sizes.size(), 3u);
  EXPECT_EQ(info.formats[0].sizes[2].width, 1280);
  EXPECT_EQ(info.formats[0].sizes[2].fps, (std::vector<double>{10, 5}));
  const auto lines = DescribeFormats(info);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "YUYV (YUYV 4:2:2): 640x480 at 30/15 fps, 160x120 at 30/15 fps, "
            "1280x720 at 10/5 fps");
  EXPECT_NE(lines[2].find("[read through OpenCV]"), std::string::npos);
}

TEST(V4l2Query, NodesThatAreNotCapturingCamerasAreNamed) {
  auto camera = testing::UvcWebcam();
  camera->capabilities = V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING;
  FakeV4l2Device meta(camera);
  const DeviceInfo info = QueryDevice(meta);
  EXPECT_TRUE(info.formats.empty());
  EXPECT_NE(ErrorOf([&] { CheckCaptureDevice(info); }).find("metadata node"), std::string::npos);

  camera->capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
  EXPECT_NE(
      ErrorOf([&] { CheckCaptureDevice(QueryDevice(meta)); }).find("does not support streaming"),
      std::string::npos);

  camera->fail[VIDIOC_QUERYCAP] = ENODEV;  // unplugged between open and query
  EXPECT_EQ(ErrorOf([&] { QueryDevice(meta); }),
            "no camera found at /dev/video-fake (device not present)");

  camera->fail[VIDIOC_QUERYCAP] = ENOTTY;
  ExitCode code{};
  EXPECT_NE(ErrorOf([&] { QueryDevice(meta); }, &code).find("not a V4L2 device"),
            std::string::npos);
  EXPECT_EQ(code, ExitCode::kBadInput);
}

TEST(V4l2Negotiation, ExactRequestsAndNearestModes) {
  auto camera = testing::UvcWebcam();
  FakeV4l2Device device(camera);
  const DeviceInfo info = QueryDevice(device);

  CaptureMode mode = ChooseCaptureMode(info, {640, 480, 30});
  EXPECT_EQ(mode.format, PixelFormat::kYuyv);
  EXPECT_TRUE(mode.exact);
  EXPECT_EQ(mode.description, "YUYV 640x480 at 30 fps");

  // YUYV gives 1280x720 at 10 fps only: MJPEG keeps the rate.
  mode = ChooseCaptureMode(info, {1280, 720, 30});
  EXPECT_EQ(mode.format, PixelFormat::kMjpeg);
  EXPECT_TRUE(mode.exact);

  // No exact size: the nearest one, and its nearest rate; the description says so.
  mode = ChooseCaptureMode(info, {1000, 700, 25});
  EXPECT_EQ(mode.format, PixelFormat::kMjpeg);
  EXPECT_EQ(mode.width, 1280);
  EXPECT_EQ(mode.fps, 30);
  EXPECT_FALSE(mode.exact);
  EXPECT_EQ(mode.description,
            "MJPEG 1280x720 at 30 fps (nearest to the requested 1000x700 at 25 fps)");

  mode = ChooseCaptureMode(info, {320, 240, 12, {PixelFormat::kYuyv}});
  EXPECT_EQ(mode.width, 160);
  EXPECT_EQ(mode.fps, 15);

  mode = ChooseCaptureMode(info, {640, 480, 30, {PixelFormat::kMjpeg, PixelFormat::kYuyv}});
  EXPECT_EQ(mode.format, PixelFormat::kMjpeg);
}

TEST(V4l2Negotiation, UnsupportedFormatsNameWhatTheDeviceHas) {
  auto camera = testing::UvcWebcam();
  camera->formats.erase(camera->formats.begin(), camera->formats.begin() + 2);  // H.264 only
  FakeV4l2Device device(camera);
  const DeviceInfo info = QueryDevice(device);
  ExitCode code{};
  const std::string error = ErrorOf([&] { ChooseCaptureMode(info, {}); }, &code);
  EXPECT_EQ(error,
            "/dev/video-fake offers no format handar reads here (it has H264; wanted YUYV, MJPEG)");
  EXPECT_EQ(code, ExitCode::kBadInput);
}

TEST(V4l2Negotiation, ThermalCameraGetsY16) {
  auto camera = testing::PureThermal();
  FakeV4l2Device device(camera);
  const CaptureMode mode = ChooseCaptureMode(QueryDevice(device), ThermalCameraOptions().request);
  EXPECT_EQ(mode.format, PixelFormat::kY16);
  EXPECT_EQ(mode.description, "Y16 160x120 at 9 fps");
}

TEST(V4l2Negotiation, StepwiseSizesAndContinuousRates) {
  auto camera = std::make_shared<FakeCamera>();
  FakeCamera::Format format{V4L2_PIX_FMT_YUYV, "YUYV 4:2:2", {}};
  format.stepwise = true;
  format.range = {160, 1280, 16, 120, 960, 8};
  format.fps_range[0] = 5;
  format.fps_range[1] = 60;
  camera->formats = {format};
  FakeV4l2Device device(camera);
  const DeviceInfo info = QueryDevice(device);
  ASSERT_EQ(info.formats.size(), 1u);
  std::vector<std::pair<int, int>> sizes;
  for (const auto& s : info.formats[0].sizes) {
    sizes.emplace_back(s.width, s.height);
    EXPECT_TRUE(s.fps_range);
    EXPECT_EQ(s.fps, (std::vector<double>{60, 5}));
  }
  // The corners and the common sizes on the 16x8 steps inside the range (not 1920x1080).
  EXPECT_EQ(
      sizes,
      (std::vector<std::pair<int, int>>{
          {160, 120}, {320, 240}, {640, 480}, {800, 600}, {1024, 768}, {1280, 720}, {1280, 960}}));
  const CaptureMode mode = ChooseCaptureMode(info, {640, 480, 25});
  EXPECT_TRUE(mode.exact);
  EXPECT_EQ(mode.fps, 25);
  EXPECT_NE(DescribeFormats(info)[0].find("640x480 at 5-60 fps"), std::string::npos);

  camera->AddFrame(GreyYuyv(640, 480, 100), 1.0);
  auto source = OpenCameraSource(std::make_unique<FakeV4l2Device>(camera), Direct(640, 480, 25));
  EXPECT_EQ(camera->set_width, 640);
  EXPECT_EQ(camera->set_fps, 25);
  Frame frame;
  EXPECT_TRUE(source->Read(frame));
}

TEST(CaptureParams, BecomeCameraOptions) {
  CaptureParams params;
  params.format = "mjpeg";
  params.width = 1280;
  params.height = 720;
  params.timeout_ms = 500;
  const CameraOptions options = ToCameraOptions(params);
  EXPECT_EQ(options.request.formats, std::vector<PixelFormat>{PixelFormat::kMjpeg});
  EXPECT_EQ(options.request.width, 1280);
  EXPECT_EQ(options.stream.timeout_ms, 500);
  EXPECT_EQ(ToCameraOptions(CaptureParams{}).request.formats,
            (std::vector<PixelFormat>{PixelFormat::kYuyv, PixelFormat::kMjpeg}));
  params.timeout_ms = 10;
  EXPECT_NE(ErrorOf([&] { ToCameraOptions(params); }).find("camera.timeout_ms"), std::string::npos);
}

}  // namespace
}  // namespace handar
