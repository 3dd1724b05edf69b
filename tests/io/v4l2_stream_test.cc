// V4L2 streaming against scripted fakes: frames, damaged frames, stalls, unplugging, busy
// devices, the capture thread, and that everything is unmapped and closed.
#include "io/v4l2_stream.h"

#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/imgcodecs.hpp>

#include "core/errors.h"
#include "fake_v4l2_device.h"
#include "io/camera_source.h"
#include "io/capture_params.h"
#include "io/frame_convert.h"
#include "io/latest_frame_source.h"
#include "io/v4l2_query.h"

namespace handar {
namespace {

using testing::Device;
using testing::Direct;
using testing::ErrorOf;
using testing::FakeCamera;
using testing::FakeV4l2Device;
using testing::GreyYuyv;
using Bytes = std::vector<uint8_t>;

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
    const uint8_t* buffer = frame.image.data;
    ASSERT_TRUE(source->Read(frame));
    EXPECT_EQ(frame.image.data, buffer);  // converted into the same buffer, no allocation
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
  for (const Case& c :
       {Case{FakeCamera::Event::kDequeueError, ENODEV, "camera /dev/video-fake was unplugged"},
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
  camera->AddFrame({}, 3.0);              // empty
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
  EXPECT_EQ(
      source->EndReason().rfind(
          "30 damaged frames in a row from /dev/video-fake (last: YUYV frame of 10 bytes is short",
          0),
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
      // A busy camera is one message and exit 2 wherever the driver says so.
      {VIDIOC_S_FMT, EBUSY, "device /dev/video-fake is busy (in use by another program)",
       ExitCode::kBadInput},
      {VIDIOC_S_PARM, EBUSY, "device /dev/video-fake is busy (in use by another program)",
       ExitCode::kBadInput},
      {VIDIOC_REQBUFS, EBUSY, "device /dev/video-fake is busy (in use by another program)",
       ExitCode::kBadInput},
      {VIDIOC_S_FMT, EINVAL, "/dev/video-fake refused the format YUYV", ExitCode::kBadInput},
      {VIDIOC_STREAMON, ENOSPC, "not enough USB bandwidth", ExitCode::kRuntimeFailure},
      {VIDIOC_QBUF, ENODEV, "no camera found at /dev/video-fake (it went away)",
       ExitCode::kBadInput},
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
