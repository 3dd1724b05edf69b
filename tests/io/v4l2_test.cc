// The V4L2 layer against scripted devices: enumeration, negotiation, streaming, damaged
// frames, stalls, unplugging, busy devices, and that everything is unmapped and closed.
#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/imgcodecs.hpp>

#include "core/errors.h"
#include "fake_v4l2_device.h"
#include "io/camera_source.h"
#include "io/frame_convert.h"
#include "io/latest_frame_source.h"
#include "io/v4l2_query.h"
#include "io/v4l2_stream.h"

namespace handar {
namespace {

using testing::FakeCamera;
using testing::FakeV4l2Device;
using Bytes = std::vector<uint8_t>;

std::unique_ptr<V4l2Device> Device(const std::shared_ptr<FakeCamera>& camera) {
  return std::make_unique<FakeV4l2Device>(camera);
}

// A YUYV frame whose every pixel pair is (y, 128, y, 128): grey level 1.164 (y - 16).
Bytes GreyYuyv(int w, int h, uint8_t y, size_t padding = 0) {
  Bytes frame((w * 2 + padding) * h, 0xEE);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) {
      frame[r * (w * 2 + padding) + 2 * x] = y;
      frame[r * (w * 2 + padding) + 2 * x + 1] = 128;
    }
  return frame;
}

std::string ErrorOf(const std::function<void()>& f, ExitCode* code = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (code) *code = e.code();
    return e.what();
  }
  return "(no error)";
}

CameraOptions Direct(int width = 640, int height = 480, double fps = 30) {
  CameraOptions options;
  options.request.width = width;
  options.request.height = height;
  options.request.fps = fps;
  options.latest_frame = false;
  options.stream.timeout_ms = 300;
  return options;
}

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
  EXPECT_EQ(lines[0], "YUYV (YUYV 4:2:2): 640x480 at 30/15 fps, 160x120 at 30/15 fps, "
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
  EXPECT_NE(ErrorOf([&] { CheckCaptureDevice(QueryDevice(meta)); }).find("does not support streaming"),
            std::string::npos);

  camera->fail[VIDIOC_QUERYCAP] = ENOTTY;
  ExitCode code{};
  EXPECT_NE(ErrorOf([&] { QueryDevice(meta); }, &code).find("not a V4L2 device"), std::string::npos);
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
  EXPECT_EQ(mode.description, "MJPEG 1280x720 at 30 fps (nearest to the requested 1000x700 at 25 fps)");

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
  EXPECT_EQ(error, "/dev/video-fake offers no format handar reads here (it has H264; wanted YUYV, MJPEG)");
  EXPECT_EQ(code, ExitCode::kBadInput);
}

TEST(V4l2Negotiation, ThermalCameraGetsY16) {
  auto camera = testing::PureThermal();
  FakeV4l2Device device(camera);
  const CaptureMode mode = ChooseCaptureMode(QueryDevice(device), ThermalCameraOptions().request);
  EXPECT_EQ(mode.format, PixelFormat::kY16);
  EXPECT_EQ(mode.description, "Y16 160x120 at 9 fps");
}

TEST(V4l2Stream, DeliversConvertedFramesWithDriverTimestamps) {
  auto camera = testing::UvcWebcam();
  camera->extra_bytes_per_line = 32;  // padded rows
  camera->AddFrame(GreyYuyv(640, 480, 16, 32), 100.25);
  camera->AddFrame(GreyYuyv(640, 480, 235, 32), 100.283333);
  {
    auto source = OpenCameraSource(Device(camera), Direct());
    EXPECT_EQ(source->Describe(), "/dev/video-fake (USB Webcam): YUYV 640x480 at 30 fps");
    EXPECT_EQ(camera->set_fourcc, V4L2_PIX_FMT_YUYV);
    EXPECT_EQ(camera->set_fps, 30);
    EXPECT_TRUE(camera->streaming);
    EXPECT_EQ(camera->mapped, 4);
    Frame frame;
    ASSERT_TRUE(source->Read(frame));
    EXPECT_EQ(frame.index, 0);
    EXPECT_DOUBLE_EQ(frame.t, 100.25);
    ASSERT_EQ(frame.image.size(), cv::Size(640, 480));
    EXPECT_EQ(frame.image.at<cv::Vec3b>(479, 639), cv::Vec3b(0, 0, 0));
    ASSERT_TRUE(source->Read(frame));
    EXPECT_EQ(frame.index, 1);
    EXPECT_NEAR(frame.t, 100.283333, 1e-6);
    EXPECT_EQ(frame.image.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));
    // Then nothing comes: the stream ends after the timeout with a message.
    EXPECT_FALSE(source->Read(frame));
    EXPECT_EQ(source->EndReason(),
              "no frame from /dev/video-fake for 0.3 s (camera stalled or disconnected)");
    EXPECT_FALSE(source->Read(frame));
  }
  EXPECT_FALSE(camera->streaming);
  EXPECT_EQ(camera->mapped, 0);
  EXPECT_TRUE(camera->buffers.empty());
  EXPECT_TRUE(camera->closed);
}

TEST(V4l2Stream, ShortStallsAndSpuriousWakeupsDoNotEndTheStream) {
  auto camera = testing::UvcWebcam();
  camera->AddError(FakeCamera::Event::kTimeout, 0);
  camera->AddError(FakeCamera::Event::kDequeueError, EAGAIN);
  camera->AddFrame(GreyYuyv(640, 480, 100), 5.0);
  auto source = OpenCameraSource(Device(camera), Direct());
  Frame frame;
  ASSERT_TRUE(source->Read(frame));
  EXPECT_EQ(frame.t, 5.0);
}

TEST(V4l2Stream, UnplugEndsTheStreamWithAMessage) {
  struct Case {
    FakeCamera::Event::Kind kind;
    int error;
    std::string reason;
  };
  for (const Case& c : {Case{FakeCamera::Event::kDequeueError, ENODEV, "camera /dev/video-fake was unplugged"},
                        Case{FakeCamera::Event::kWaitError, ENODEV, "camera /dev/video-fake was unplugged"},
                        Case{FakeCamera::Event::kDequeueError, EIO,
                             "camera /dev/video-fake stopped with an I/O error (unplugged?)"}}) {
    auto camera = testing::UvcWebcam();
    camera->AddFrame(GreyYuyv(640, 480, 100), 1.0);
    camera->AddError(c.kind, c.error);
    camera->AddFrame(GreyYuyv(640, 480, 100), 2.0);  // never reached
    {
      auto source = OpenCameraSource(Device(camera), Direct());
      Frame frame;
      EXPECT_TRUE(source->Read(frame));
      EXPECT_FALSE(source->Read(frame));
      EXPECT_EQ(source->EndReason(), c.reason);
      EXPECT_FALSE(source->Read(frame));
    }
    EXPECT_EQ(camera->mapped, 0);
    EXPECT_TRUE(camera->closed);
  }
}

TEST(V4l2Stream, DamagedFramesAreSkippedAndCounted) {
  auto camera = testing::UvcWebcam();
  camera->AddFrame(GreyYuyv(640, 480, 100), 1.0);
  camera->events.back().flags |= V4L2_BUF_FLAG_ERROR;
  camera->AddFrame(Bytes(1000, 0), 2.0);  // short
  camera->AddFrame({}, 3.0);             // empty
  camera->AddFrame(GreyYuyv(640, 480, 100), 4.0);
  auto camera_source = OpenCameraSource(Device(camera), Direct());
  Frame frame;
  ASSERT_TRUE(camera_source->Read(frame));
  EXPECT_EQ(frame.t, 4.0);
  EXPECT_EQ(frame.index, 0);
  const auto& stream = dynamic_cast<V4l2Source&>(*camera_source).stream();
  EXPECT_EQ(stream.damaged_frames(), 3);
}

TEST(V4l2Stream, EndlessDamageEndsTheStream) {
  auto camera = testing::UvcWebcam();
  for (int i = 0; i < 40; ++i) camera->AddFrame(Bytes(10, 0), i);
  auto source = OpenCameraSource(Device(camera), Direct());
  Frame frame;
  EXPECT_FALSE(source->Read(frame));
  EXPECT_EQ(source->EndReason().rfind("30 damaged frames in a row from /dev/video-fake (last: YUYV frame of 10 bytes is short", 0),
            0u)
      << source->EndReason();
}

TEST(V4l2Stream, MjpegWithoutHuffmanTablesAndSizeFromTheDriver) {
  auto camera = testing::UvcWebcam();
  cv::Mat image(720, 1280, CV_8UC3, cv::Scalar(20, 120, 220));
  Bytes jpeg;
  cv::imencode(".jpg", image, jpeg);
  // Drop the DHT segments (bytes FF C4 + length) as webcams do.
  for (size_t pos = 2; pos + 4 < jpeg.size() && jpeg[pos + 1] != 0xDA;) {
    const size_t size = 2 + ((jpeg[pos + 2] << 8) | jpeg[pos + 3]);
    if (jpeg[pos + 1] == 0xC4)
      jpeg.erase(jpeg.begin() + pos, jpeg.begin() + pos + size);
    else
      pos += size;
  }
  camera->AddFrame(jpeg, 7.0);
  auto source = OpenCameraSource(Device(camera), Direct(1280, 720, 30));
  EXPECT_EQ(camera->set_fourcc, V4L2_PIX_FMT_MJPEG);
  Frame frame;
  ASSERT_TRUE(source->Read(frame));
  ASSERT_EQ(frame.image.size(), cv::Size(1280, 720));
  const cv::Vec3b p = frame.image.at<cv::Vec3b>(360, 640);
  EXPECT_NEAR(p[0], 20, 3);
  EXPECT_NEAR(p[1], 120, 3);
  EXPECT_NEAR(p[2], 220, 3);
}

TEST(V4l2Stream, ThermalY16FramesKeepTheirValues) {
  auto camera = testing::PureThermal();
  Bytes y16(160 * 120 * 2);
  for (size_t i = 0; i < y16.size(); i += 2) {
    y16[i] = 30400 & 0xFF;  // 30400 cK = 30.85 °C
    y16[i + 1] = 30400 >> 8;
  }
  camera->AddFrame(y16, 3.5);
  CameraOptions options = ThermalCameraOptions();
  options.latest_frame = false;
  auto source = OpenCameraSource(Device(camera), options);
  EXPECT_EQ(source->Describe(), "/dev/video-fake (PureThermal (fw:v1.3.0)): Y16 160x120 at 9 fps");
  Frame frame;
  ASSERT_TRUE(source->Read(frame));
  ASSERT_EQ(frame.image.type(), CV_16UC1);
  EXPECT_EQ(frame.image.at<uint16_t>(60, 80), 30400);
}

TEST(V4l2Stream, WithoutDriverTimestampsTheMonotonicClockIsUsed) {
  auto camera = testing::UvcWebcam();
  camera->AddFrame(GreyYuyv(640, 480, 100), 0);
  camera->events.back().flags = 0;
  auto source = OpenCameraSource(Device(camera), Direct());
  const double before = MonotonicSeconds();
  Frame frame;
  ASSERT_TRUE(source->Read(frame));
  EXPECT_GE(frame.t, before);
  EXPECT_LE(frame.t, MonotonicSeconds());
}

TEST(V4l2Stream, BusyAndFailingSetupIsAClearErrorAndLeavesNothingMapped) {
  struct Case {
    unsigned long request;
    int error;
    std::string message;
    ExitCode code;
  };
  const Case cases[] = {
      {VIDIOC_S_FMT, EBUSY, "/dev/video-fake is busy (another program is capturing from it)",
       ExitCode::kRuntimeFailure},
      {VIDIOC_REQBUFS, EBUSY, "/dev/video-fake is busy (another program is capturing from it)",
       ExitCode::kRuntimeFailure},
      {VIDIOC_S_FMT, EINVAL, "/dev/video-fake refused the format YUYV", ExitCode::kBadInput},
      {VIDIOC_STREAMON, ENOSPC, "not enough USB bandwidth", ExitCode::kRuntimeFailure},
      {VIDIOC_QBUF, ENODEV, "no camera found at /dev/video-fake (it went away)", ExitCode::kBadInput},
  };
  for (const Case& c : cases) {
    auto camera = testing::UvcWebcam();
    camera->fail[c.request] = c.error;
    ExitCode code{};
    const std::string error = ErrorOf([&] { OpenCameraSource(Device(camera), Direct()); }, &code);
    EXPECT_NE(error.find(c.message), std::string::npos) << error;
    EXPECT_EQ(code, c.code) << error;
    EXPECT_EQ(camera->mapped, 0) << error;
    EXPECT_FALSE(camera->streaming) << error;
    EXPECT_TRUE(camera->closed) << error;
  }
}

TEST(V4l2Stream, WithoutFrameRateControlTheDriverRateIsKept) {
  auto camera = testing::UvcWebcam();
  camera->sets_frame_rate = false;
  camera->AddFrame(GreyYuyv(640, 480, 100), 1.0);
  auto source = OpenCameraSource(Device(camera), Direct());
  Frame frame;
  EXPECT_TRUE(source->Read(frame));
  EXPECT_EQ(dynamic_cast<V4l2Source&>(*source).stream().fps(), 0.0);
}

TEST(CameraSource, CaptureThreadHandsOverFramesAndEndsWithTheReason) {
  auto camera = testing::UvcWebcam();
  for (int i = 0; i < 5; ++i) camera->AddFrame(GreyYuyv(640, 480, 16 + 40 * i), 10.0 + i);
  camera->AddError(FakeCamera::Event::kDequeueError, ENODEV);
  CameraOptions options = Direct();
  options.latest_frame = true;
  auto source = OpenCameraSource(Device(camera), options);
  ASSERT_NE(dynamic_cast<LatestFrameSource*>(source.get()), nullptr);
  EXPECT_EQ(source->Describe(), "/dev/video-fake (USB Webcam): YUYV 640x480 at 30 fps");
  Frame frame;
  int64_t last = -1;
  while (source->Read(frame)) {
    EXPECT_GT(frame.index, last);
    EXPECT_EQ(frame.t, 10.0 + frame.index);
    last = frame.index;
  }
  EXPECT_EQ(last, 4);  // the newest frame is always the last one handed over
  EXPECT_EQ(source->EndReason(), "camera /dev/video-fake was unplugged");
}

TEST(CameraSource, StopsPromptlyWhileWaitingForAFrame) {
  auto camera = testing::UvcWebcam();
  camera->waits_take_time = true;
  CameraOptions options = Direct();
  options.latest_frame = true;
  options.stream.timeout_ms = 60000;
  const auto start = std::chrono::steady_clock::now();
  {
    auto source = OpenCameraSource(Device(camera), options);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 10.0);  // not the 60 s timeout
  EXPECT_TRUE(camera->closed);
  EXPECT_EQ(camera->mapped, 0);
}

}  // namespace
}  // namespace handar
