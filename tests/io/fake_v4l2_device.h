// A scripted V4L2 device for the tests: the formats, sizes and rates it offers, the frames
// and errors it delivers in order, ioctls made to fail; and what was done to it
// (format set, buffers requested and mapped, streaming, closed), for the tests to check.
#pragma once

#include <linux/videodev2.h>

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "io/camera_source.h"
#include "io/v4l2_device.h"

namespace handar::testing {

struct FakeCamera {
  struct Size {
    int width, height;
    std::vector<double> fps;
  };
  struct Format {
    uint32_t fourcc;
    std::string description;
    std::vector<Size> sizes;
    bool compressed = false;
    // Instead of `sizes`: any size in this range (stepwise), at any rate in fps_range.
    bool stepwise = false;
    v4l2_frmsize_stepwise range{};
    double fps_range[2] = {0, 0};  // lowest, highest
  };
  // What the next wait/dequeue sees. After the last event every wait times out.
  struct Event {
    enum Kind { kFrame, kTimeout, kWaitError, kDequeueError } kind = kFrame;
    std::vector<uint8_t> bytes;  // kFrame: the payload
    uint32_t flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    double timestamp = 0;  // seconds
    int error = 0;         // kWaitError, kDequeueError: the errno value
  };

  // The script.
  std::string driver = "uvcvideo", card = "Fake Camera", bus = "usb-fake-1";
  uint32_t capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  bool sets_frame_rate = true;
  size_t extra_bytes_per_line = 0;  // row padding of raw formats
  uint32_t max_buffers = 8;
  std::vector<Format> formats;
  std::deque<Event> events;
  std::map<unsigned long, int> fail;  // ioctl request -> errno it returns
  // Waits that time out take real time (up to the timeout), as poll does.
  bool waits_take_time = false;

  // What happened.
  uint32_t set_fourcc = 0;
  int set_width = 0, set_height = 0;
  size_t set_bytes_per_line = 0, set_image_size = 0;
  double set_fps = 0;
  Size stepwise_size{0, 0, {}};  // the size set on a stepwise format
  std::vector<std::vector<uint8_t>> buffers;
  int mapped = 0;
  int queued = 0;
  bool streaming = false;
  bool closed = false;
  int waits = 0;

  void AddFrame(std::vector<uint8_t> bytes, double timestamp) {
    Event e;
    e.bytes = std::move(bytes);
    e.timestamp = timestamp;
    events.push_back(std::move(e));
  }
  void AddError(Event::Kind kind, int error) {
    Event e;
    e.kind = kind;
    e.error = error;
    events.push_back(e);
  }
};

class FakeV4l2Device : public V4l2Device {
 public:
  explicit FakeV4l2Device(std::shared_ptr<FakeCamera> camera, std::string path = "/dev/video-fake")
      : camera_(std::move(camera)), path_(std::move(path)) {}
  ~FakeV4l2Device() override { camera_->closed = true; }

  int Ioctl(unsigned long request, void* arg) override;
  void* Map(size_t length, uint32_t offset, int* error) override;
  void Unmap(void* address, size_t length) override;
  int WaitForFrame(int timeout_ms) override;
  const std::string& path() const override { return path_; }

 private:
  const FakeCamera::Format* FindFormat(uint32_t fourcc) const;
  int SetFormat(v4l2_format* format);
  int SetFrameRate(v4l2_streamparm* parm);
  int Dequeue(v4l2_buffer* buffer);

  std::shared_ptr<FakeCamera> camera_;
  std::string path_;
  std::vector<bool> queued_;
  uint32_t sequence_ = 0;
};

// A UVC webcam as they commonly are: YUYV up to 1280x720 (10 fps there), MJPEG up to
// 1920x1080 at 30 fps, and an H.264 format handar does not read.
std::shared_ptr<FakeCamera> UvcWebcam();
// A PureThermal board with a Lepton 3.x: UYVY, Y16 and GREY at 160x120, 9 fps.
std::shared_ptr<FakeCamera> PureThermal();

// Helpers shared by the V4L2 tests.
inline std::unique_ptr<V4l2Device> Device(const std::shared_ptr<FakeCamera>& camera) {
  return std::make_unique<FakeV4l2Device>(camera);
}

// A YUYV frame whose every pixel pair is (y, 128, y, 128): grey level 1.164 (y - 16).
inline std::vector<uint8_t> GreyYuyv(int w, int h, uint8_t y, size_t padding = 0) {
  std::vector<uint8_t> frame((w * 2 + padding) * h, 0xEE);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) {
      frame[r * (w * 2 + padding) + 2 * x] = y;
      frame[r * (w * 2 + padding) + 2 * x + 1] = 128;
    }
  return frame;
}

// The message of the Error `f` throws (and its exit code in *code).
inline std::string ErrorOf(const std::function<void()>& f, ExitCode* code = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (code) *code = e.code();
    return e.what();
  }
  return "(no error)";
}

// Reads the fake without a capture thread, and gives up after 0.3 s without frames.
inline CameraOptions Direct(int width = 640, int height = 480, double fps = 30) {
  CameraOptions options;
  options.request.width = width;
  options.request.height = height;
  options.request.fps = fps;
  options.latest_frame = false;
  options.stream.timeout_ms = 300;
  return options;
}

}  // namespace handar::testing
