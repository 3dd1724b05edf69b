#include "io/camera_source.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/errors.h"
#include "io/capture_params.h"
#include "io/latest_frame_source.h"
#include "io/video_capture_source.h"

namespace handar {
namespace {

bool OffersAnyOf(const DeviceInfo& info, const std::vector<PixelFormat>& formats) {
  return std::any_of(info.formats.begin(), info.formats.end(), [&](const FormatInfo& f) {
    const auto format = PixelFormatOfFourcc(f.fourcc);
    return format && std::find(formats.begin(), formats.end(), *format) != formats.end();
  });
}

std::unique_ptr<FrameSource> Wrap(std::unique_ptr<FrameSource> source,
                                  const CameraOptions& options) {
  if (!options.latest_frame) return source;
  return std::make_unique<LatestFrameSource>(std::move(source));
}

}  // namespace

V4l2Source::V4l2Source(std::unique_ptr<V4l2Device> device, const DeviceInfo& info,
                       const CaptureRequest& request, const V4l2StreamOptions& options)
    : info_(info) {
  CheckCaptureDevice(info_);
  mode_ = ChooseCaptureMode(info_, request);
  stream_ = std::make_unique<V4l2Stream>(std::move(device), mode_, options);
  const FrameLayout& set = stream_->layout();
  description_ =
      info_.path + (info_.card.empty() ? "" : " (" + info_.card + ")") + ": " + mode_.description;
  if (set.width != mode_.width || set.height != mode_.height)
    description_ +=
        "; the driver set " + std::to_string(set.width) + "x" + std::to_string(set.height);
  char rate[48];
  if (stream_->fps() > 0 &&
      std::abs(stream_->fps() - mode_.fps) > 0.01 * std::max(1.0, mode_.fps)) {
    std::snprintf(rate, sizeof(rate), "; the driver set %.3g fps", stream_->fps());
    description_ += rate;
  }
}

CameraOptions ToCameraOptions(const CaptureParams& params) {
  ValidateParams(params, "camera");
  CameraOptions options;
  options.request.width = params.width;
  options.request.height = params.height;
  options.request.fps = params.fps;
  if (params.format == "yuyv") options.request.formats = {PixelFormat::kYuyv};
  if (params.format == "mjpeg") options.request.formats = {PixelFormat::kMjpeg};
  options.stream.timeout_ms = params.timeout_ms;
  options.stream.buffer_count = params.buffers;
  return options;
}

CameraOptions ThermalCameraOptions() {
  CameraOptions options;
  options.request = {160, 120, 9, {PixelFormat::kY16}};
  options.opencv_fallback = false;
  return options;
}

std::string CameraPathOfSpec(const std::string& spec) {
  const bool index =
      !spec.empty() && spec.size() < 4 &&
      std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c); });
  if (index) return "/dev/video" + spec;
  // A video file or folder that happens to live under /dev (say /dev/shm) is not a camera.
  std::error_code ec;
  const auto status = std::filesystem::status(spec, ec);
  if (spec.rfind("/dev/", 0) == 0 && !std::filesystem::is_regular_file(status) &&
      !std::filesystem::is_directory(status))
    return spec;
  return {};
}

std::unique_ptr<FrameSource> OpenCameraSource(const std::string& path,
                                              const CameraOptions& options) {
  std::unique_ptr<V4l2Device> device = OpenV4l2Device(path);
  const DeviceInfo info = QueryDevice(*device);
  CheckCaptureDevice(info);
  if (options.opencv_fallback && !info.formats.empty() &&
      !OffersAnyOf(info, options.request.formats)) {
    device.reset();  // OpenCV opens the node itself
    try {
      const CaptureRequest& r = options.request;
      return Wrap(std::make_unique<OpenCvCameraSource>(path, r.width, r.height, r.fps), options);
    } catch (const Error&) {
      // Report what the device offers instead (ChooseCaptureMode's message).
      ChooseCaptureMode(info, options.request);
      throw;
    }
  }
  return Wrap(
      std::make_unique<V4l2Source>(std::move(device), info, options.request, options.stream),
      options);
}

std::unique_ptr<FrameSource> OpenCameraSource(std::unique_ptr<V4l2Device> device,
                                              const CameraOptions& options) {
  const DeviceInfo info = QueryDevice(*device);
  return Wrap(
      std::make_unique<V4l2Source>(std::move(device), info, options.request, options.stream),
      options);
}

}  // namespace handar
