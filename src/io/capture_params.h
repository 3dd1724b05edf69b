// The camera settings of the config file ("camera" section): what to ask the webcam for
// and how long to wait for it. Turned into CameraOptions for OpenFrameSource.
#pragma once

#include <string>

#include "core/params.h"
#include "io/camera_source.h"

namespace handar {

struct CaptureParams {
  int width = 640;
  int height = 480;
  double fps = 30;
  std::string format = "auto";  // auto: YUYV, else MJPEG, at the nearest size and rate
  int timeout_ms = 3000;
  int buffers = 4;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("width", self.width, IntRange{16, kMaxFrameSide}, "requested frame width, px");
    v("height", self.height, IntRange{16, kMaxFrameSide}, "requested frame height, px");
    v("fps", self.fps, RealRange{1, 240}, "requested frame rate");
    v("format", self.format, Choices{"auto", "yuyv", "mjpeg"},
      "pixel format: auto prefers YUYV, then MJPEG");
    v("timeout_ms", self.timeout_ms, IntRange{100, 60000},
      "no frame for this long ends the stream (stalled camera)");
    v("buffers", self.buffers, IntRange{2, 32}, "driver buffers for mmap streaming");
  }
};

CameraOptions ToCameraOptions(const CaptureParams& params);

}  // namespace handar
