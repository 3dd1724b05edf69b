#include "io/v4l2_query.h"

#include <linux/videodev2.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <tuple>

#include "core/errors.h"

namespace handar {
namespace {

// Enumerations stop here even if a driver never says EINVAL.
constexpr uint32_t kMaxEnumerated = 256;

std::string CString(const uint8_t* text, size_t size) {
  return std::string(reinterpret_cast<const char*>(text),
                     strnlen(reinterpret_cast<const char*>(text), size));
}

// An enumeration ioctl: true for an entry, false at the end of the list (EINVAL, or any
// error but a vanished device, which throws).
bool Enumerate(V4l2Device& device, unsigned long request, void* arg) {
  const int error = device.Ioctl(request, arg);
  if (error == 0) return true;
  if (error == ENODEV)
    throw InputError("no camera found at " + device.path() + " (it went away while being read)");
  return false;
}

double FpsOfInterval(const v4l2_fract& interval) {
  return interval.numerator == 0 ? 0.0 : double(interval.denominator) / interval.numerator;
}

void ReadFrameRates(V4l2Device& device, uint32_t fourcc, FrameSizeInfo* size) {
  for (uint32_t index = 0; index < kMaxEnumerated; ++index) {
    v4l2_frmivalenum ival{};
    ival.index = index;
    ival.pixel_format = fourcc;
    ival.width = static_cast<uint32_t>(size->width);
    ival.height = static_cast<uint32_t>(size->height);
    if (!Enumerate(device, VIDIOC_ENUM_FRAMEINTERVALS, &ival)) break;
    if (ival.type == V4L2_FRMIVAL_TYPE_DISCRETE) {
      size->fps.push_back(FpsOfInterval(ival.discrete));
    } else {  // the shortest interval is the highest rate
      size->fps.push_back(FpsOfInterval(ival.stepwise.min));
      size->fps.push_back(FpsOfInterval(ival.stepwise.max));
      size->fps_range = true;
      break;
    }
  }
  std::erase_if(size->fps, [](double f) { return !(f > 0); });
  std::sort(size->fps.begin(), size->fps.end(), std::greater<>());
  size->fps.erase(std::unique(size->fps.begin(), size->fps.end()), size->fps.end());
}

// Stepwise or continuous sizes: the usual camera sizes that fit the steps, and the corners.
std::vector<std::pair<int, int>> SizesInRange(const v4l2_frmsize_stepwise& range) {
  const auto fits = [&](uint32_t w, uint32_t h) {
    const uint32_t sw = std::max<uint32_t>(range.step_width, 1);
    const uint32_t sh = std::max<uint32_t>(range.step_height, 1);
    return w >= range.min_width && w <= range.max_width && h >= range.min_height &&
           h <= range.max_height && (w - range.min_width) % sw == 0 &&
           (h - range.min_height) % sh == 0;
  };
  std::vector<std::pair<int, int>> sizes;
  const std::pair<uint32_t, uint32_t> common[] = {{160, 120},  {320, 240},  {640, 480},  {800, 600},
                                                  {1024, 768}, {1280, 720}, {1920, 1080}};
  sizes.emplace_back(range.min_width, range.min_height);
  for (const auto& [w, h] : common)
    if (fits(w, h)) sizes.emplace_back(w, h);
  sizes.emplace_back(range.max_width, range.max_height);
  std::erase_if(sizes, [](const auto& s) { return s.first <= 0 || s.second <= 0; });
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  return sizes;
}

void ReadFrameSizes(V4l2Device& device, FormatInfo* format) {
  for (uint32_t index = 0; index < kMaxEnumerated; ++index) {
    v4l2_frmsizeenum fs{};
    fs.index = index;
    fs.pixel_format = format->fourcc;
    if (!Enumerate(device, VIDIOC_ENUM_FRAMESIZES, &fs)) break;
    std::vector<std::pair<int, int>> sizes;
    if (fs.type == V4L2_FRMSIZE_TYPE_DISCRETE)
      sizes.emplace_back(fs.discrete.width, fs.discrete.height);
    else
      sizes = SizesInRange(fs.stepwise);
    for (const auto& [w, h] : sizes) {
      if (w < 1 || h < 1 || w > kMaxFrameSide || h > kMaxFrameSide) continue;
      FrameSizeInfo size{w, h, {}, false};
      ReadFrameRates(device, format->fourcc, &size);
      format->sizes.push_back(std::move(size));
    }
    if (fs.type != V4L2_FRMSIZE_TYPE_DISCRETE) break;
  }
}

std::string FormatFps(double fps) {
  std::ostringstream out;
  out << std::setprecision(3) << fps;
  return out.str();
}

std::string ModeText(const std::string& format, int width, int height, double fps) {
  std::string text = format + " " + std::to_string(width) + "x" + std::to_string(height);
  if (fps > 0) text += " at " + FormatFps(fps) + " fps";
  return text;
}

}  // namespace

DeviceInfo QueryDevice(V4l2Device& device) {
  DeviceInfo info;
  info.path = device.path();
  v4l2_capability cap{};
  const int error = device.Ioctl(VIDIOC_QUERYCAP, &cap);
  if (error == ENOTTY || error == EINVAL)
    throw InputError(info.path + " is not a camera (not a V4L2 device)");
  if (error == ENODEV)
    throw InputError("no camera found at " + info.path + " (device not present)");
  if (error != 0) throw RuntimeFailure("cannot query " + info.path + ": " + std::strerror(error));
  info.driver = CString(cap.driver, sizeof(cap.driver));
  info.card = CString(cap.card, sizeof(cap.card));
  info.bus = CString(cap.bus_info, sizeof(cap.bus_info));
  info.capabilities =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  info.capture = info.capabilities & V4L2_CAP_VIDEO_CAPTURE;
  info.streaming = info.capabilities & V4L2_CAP_STREAMING;
  if (!info.capture) return info;

  for (uint32_t index = 0; index < kMaxEnumerated; ++index) {
    v4l2_fmtdesc desc{};
    desc.index = index;
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (!Enumerate(device, VIDIOC_ENUM_FMT, &desc)) break;
    FormatInfo format;
    format.fourcc = desc.pixelformat;
    format.description = CString(desc.description, sizeof(desc.description));
    format.compressed = desc.flags & V4L2_FMT_FLAG_COMPRESSED;
    ReadFrameSizes(device, &format);
    info.formats.push_back(std::move(format));
  }
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  info.sets_frame_rate = device.Ioctl(VIDIOC_G_PARM, &parm) == 0 &&
                         (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME);
  return info;
}

void CheckCaptureDevice(const DeviceInfo& info) {
  const std::string what = info.path + (info.card.empty() ? "" : " (" + info.card + ")");
  if (!info.capture) {
    std::string kind = "not a video capture device";
    if (info.capabilities & V4L2_CAP_META_CAPTURE)
      kind += " (a metadata node; the camera's video is usually the node before it)";
    else if (info.capabilities & V4L2_CAP_VIDEO_CAPTURE_MPLANE)
      kind += " (multi-planar capture is not supported)";
    else if (info.capabilities & (V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_VIDEO_M2M))
      kind += " (a video output or codec node)";
    throw InputError(what + " is " + kind);
  }
  if (!info.streaming) throw InputError(what + " does not support streaming capture");
}

std::optional<PixelFormat> PixelFormatOfFourcc(uint32_t fourcc) {
  switch (fourcc) {
    case V4L2_PIX_FMT_YUYV:
      return PixelFormat::kYuyv;
    case V4L2_PIX_FMT_MJPEG:
    case V4L2_PIX_FMT_JPEG:
      return PixelFormat::kMjpeg;
    case V4L2_PIX_FMT_Y16:
      return PixelFormat::kY16;
    case V4L2_PIX_FMT_GREY:
      return PixelFormat::kGrey;
    default:
      return std::nullopt;
  }
}

uint32_t FourccOfPixelFormat(PixelFormat format) {
  switch (format) {
    case PixelFormat::kYuyv:
      return V4L2_PIX_FMT_YUYV;
    case PixelFormat::kMjpeg:
      return V4L2_PIX_FMT_MJPEG;
    case PixelFormat::kY16:
      return V4L2_PIX_FMT_Y16;
    case PixelFormat::kGrey:
      return V4L2_PIX_FMT_GREY;
  }
  return 0;
}

CaptureMode ChooseCaptureMode(const DeviceInfo& info, const CaptureRequest& request) {
  using Cost = std::tuple<int, double, size_t>;  // size distance, rate distance, format rank
  std::optional<Cost> best_cost;
  CaptureMode best;
  const auto consider = [&](PixelFormat format, size_t rank, int w, int h, const FrameSizeInfo* s) {
    double fps = 0, fps_cost = 0;
    if (s != nullptr && !s->fps.empty()) {
      if (s->fps_range && request.fps <= s->fps.front() && request.fps >= s->fps.back()) {
        fps = request.fps;
      } else {
        fps = s->fps.front();
        for (double f : s->fps)
          if (std::abs(f - request.fps) < std::abs(fps - request.fps)) fps = f;
      }
      fps_cost = std::abs(fps - request.fps);
    }
    const Cost cost{std::abs(w - request.width) + std::abs(h - request.height), fps_cost, rank};
    if (best_cost && !(cost < *best_cost)) return;
    best_cost = cost;
    best.format = format;
    best.width = w;
    best.height = h;
    best.fps = fps;
    best.exact = std::get<0>(cost) == 0 && fps_cost <= 0.01 * request.fps;
  };
  std::string offered;
  for (const FormatInfo& f : info.formats) {
    offered += (offered.empty() ? "" : ", ") + FourccToString(f.fourcc);
    const std::optional<PixelFormat> format = PixelFormatOfFourcc(f.fourcc);
    if (!format) continue;
    const auto it = std::find(request.formats.begin(), request.formats.end(), *format);
    if (it == request.formats.end()) continue;
    const size_t rank = static_cast<size_t>(it - request.formats.begin());
    // A driver that lists no sizes is asked for the requested one (S_FMT adjusts it).
    if (f.sizes.empty()) consider(*format, rank, request.width, request.height, nullptr);
    for (const FrameSizeInfo& s : f.sizes) consider(*format, rank, s.width, s.height, &s);
  }
  if (!best_cost) {
    std::string wanted;
    for (PixelFormat f : request.formats)
      wanted += (wanted.empty() ? "" : ", ") + PixelFormatName(f);
    if (offered.empty()) throw InputError(info.path + " lists no capture formats");
    throw InputError(info.path + " offers no format handar reads here (it has " + offered +
                     "; wanted " + wanted + ")");
  }
  best.description = ModeText(PixelFormatName(best.format), best.width, best.height, best.fps);
  if (!best.exact)
    best.description += " (nearest to the requested " + std::to_string(request.width) + "x" +
                        std::to_string(request.height) + " at " + FormatFps(request.fps) + " fps)";
  return best;
}

std::vector<std::string> DescribeFormats(const DeviceInfo& info) {
  std::vector<std::string> lines;
  for (const FormatInfo& f : info.formats) {
    std::string line = FourccToString(f.fourcc) + " (" + f.description + "):";
    if (f.sizes.empty()) line += " sizes not listed";
    for (size_t i = 0; i < f.sizes.size(); ++i) {
      const FrameSizeInfo& s = f.sizes[i];
      line += (i ? ", " : " ") + std::to_string(s.width) + "x" + std::to_string(s.height);
      if (s.fps.empty()) continue;
      line += " at ";
      if (s.fps_range) {
        line += FormatFps(s.fps.back()) + "-" + FormatFps(s.fps.front());
      } else {
        for (size_t k = 0; k < s.fps.size(); ++k) line += (k ? "/" : "") + FormatFps(s.fps[k]);
      }
      line += " fps";
    }
    if (!PixelFormatOfFourcc(f.fourcc)) line += "  [read through OpenCV]";
    lines.push_back(line);
  }
  return lines;
}

}  // namespace handar
