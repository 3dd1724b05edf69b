// What a V4L2 device offers (capabilities, formats, frame sizes and rates) and the choice
// of a capture mode from it: the requested size and rate when offered, the nearest
// otherwise, with a sentence saying what was chosen.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/frame_convert.h"
#include "io/v4l2_device.h"

namespace handar {

struct FrameSizeInfo {
  int width = 0;
  int height = 0;
  // Frame rates offered at this size, highest first. With `fps_range` the device takes
  // any rate in [fps.back(), fps.front()] (stepwise or continuous intervals).
  std::vector<double> fps;
  bool fps_range = false;
};

struct FormatInfo {
  uint32_t fourcc = 0;
  std::string description;  // the driver's, e.g. "YUYV 4:2:2"
  bool compressed = false;
  // Frame sizes: the discrete list, or for stepwise/continuous sizes the common sizes
  // inside the range plus its corners.
  std::vector<FrameSizeInfo> sizes;
};

struct DeviceInfo {
  std::string path;
  std::string driver, card, bus;
  uint32_t capabilities = 0;  // the node's V4L2_CAP_* (device_caps when the driver sets them)
  bool capture = false;       // single-planar video capture
  bool streaming = false;     // mmap streaming I/O
  bool sets_frame_rate = false;
  std::vector<FormatInfo> formats;  // only read for capture devices
};

// VIDIOC_QUERYCAP, then for capture devices VIDIOC_ENUM_FMT, ENUM_FRAMESIZES and
// ENUM_FRAMEINTERVALS. Throws InputError when the node is not a V4L2 device, and when
// it vanishes while being read.
DeviceInfo QueryDevice(V4l2Device& device);

// Throws InputError unless the device can stream video frames: names what it is instead
// (an output or metadata node, multi-planar, no streaming I/O).
void CheckCaptureDevice(const DeviceInfo& info);

// The pixel format handar converts for a fourcc (YUYV/YUY2, MJPG/JPEG, Y16, GREY).
std::optional<PixelFormat> PixelFormatOfFourcc(uint32_t fourcc);
uint32_t FourccOfPixelFormat(PixelFormat format);

struct CaptureRequest {
  int width = 640;
  int height = 480;
  double fps = 30;
  // Formats acceptable, most preferred first.
  std::vector<PixelFormat> formats = {PixelFormat::kYuyv, PixelFormat::kMjpeg};
};

struct CaptureMode {
  PixelFormat format = PixelFormat::kYuyv;
  int width = 0;
  int height = 0;
  double fps = 0;      // 0 when the device lists no rates
  bool exact = false;  // the request was offered as asked
  // "YUYV 640x480 at 30 fps" (+ " (requested ...)" when not exact).
  std::string description;
};

// The closest offered mode: the size nearest the request first, then the rate nearest
// it, then the format earliest in request.formats (so 1280x720 at 30 fps takes MJPEG when
// YUYV only gives 10 fps there). Throws InputError naming the formats the device has when
// it offers none of request.formats.
CaptureMode ChooseCaptureMode(const DeviceInfo& info, const CaptureRequest& request);

// One line per format: "YUYV (YUYV 4:2:2): 640x480 at 30/15 fps, 1280x720 at 10 fps".
std::vector<std::string> DescribeFormats(const DeviceInfo& info);

}  // namespace handar
