// Cameras as frame sources: a V4L2 device streamed by the device layer (YUYV or MJPEG
// for webcams, Y16 for a thermal camera), OpenCV's VideoCapture for a webcam whose formats
// that layer does not convert, and a capture thread handing over the newest frame.
#pragma once

#include <memory>
#include <string>

#include "io/frame_source.h"
#include "io/v4l2_device.h"
#include "io/v4l2_query.h"
#include "io/v4l2_stream.h"

namespace handar {

// Reads one V4L2 device: Read blocks until its next frame (up to the stream's timeout).
class V4l2Source : public FrameSource {
 public:
  // Checks that `info` (QueryDevice of `device`) is a streaming capture device, chooses the
  // mode nearest `request` and starts streaming. Throws as CheckCaptureDevice,
  // ChooseCaptureMode and V4l2Stream do.
  V4l2Source(std::unique_ptr<V4l2Device> device, const DeviceInfo& info,
             const CaptureRequest& request, const V4l2StreamOptions& options = {});
  bool Read(Frame& frame) override { return stream_->Next(&frame); }
  std::string EndReason() const override { return stream_->EndReason(); }
  std::string Name() const override { return info_.path; }
  // "/dev/video0 (USB Camera): YUYV 640x480 at 30 fps", with what the driver changed.
  std::string Describe() const override { return description_; }
  void RequestStop() override { stream_->RequestStop(); }
  const DeviceInfo& info() const { return info_; }
  const CaptureMode& mode() const { return mode_; }
  const V4l2Stream& stream() const { return *stream_; }

 private:
  DeviceInfo info_;
  CaptureMode mode_;
  std::unique_ptr<V4l2Stream> stream_;
  std::string description_;
};

struct CameraOptions {
  CaptureRequest request;  // 640x480 at 30 fps, YUYV before MJPEG
  V4l2StreamOptions stream;
  // Read by a capture thread that keeps only the newest frame (LatestFrameSource).
  bool latest_frame = true;
  // A device offering none of request.formats is read through OpenCV's VideoCapture.
  bool opencv_fallback = true;
};

// The request for a FLIR Lepton 3.x on a PureThermal board: Y16 (centikelvin, TLinear
// mode) at 160x120 and 9 fps, no OpenCV fallback (it would lose the 16-bit values).
CameraOptions ThermalCameraOptions();

// "/dev/video3" for "3" or "/dev/video3"; empty when `spec` names no camera (also for a
// file or folder under /dev).
std::string CameraPathOfSpec(const std::string& spec);

// Opens the camera at a device path. Throws InputError "no camera found at ..." when the
// path does not exist, and the errors of OpenV4l2Device, QueryDevice, CheckCaptureDevice,
// ChooseCaptureMode and V4l2Stream.
std::unique_ptr<FrameSource> OpenCameraSource(const std::string& path,
                                              const CameraOptions& options = {});
// The same for a device already open (tests pass a scripted fake); no OpenCV fallback.
std::unique_ptr<FrameSource> OpenCameraSource(std::unique_ptr<V4l2Device> device,
                                              const CameraOptions& options = {});

}  // namespace handar
