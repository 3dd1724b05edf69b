// One entry point for every kind of input: OpenFrameSource("/dev/video0"), ("0"), a video
// file or a folder of images.
#pragma once

#include <memory>
#include <string>

#include "io/camera_source.h"
#include "io/frame_source.h"

namespace handar {

struct SourceOptions {
  CameraOptions camera;    // for device paths and indices
  double folder_fps = 30;  // frame times of image folders
};

// `spec` is a camera ("/dev/videoN" or the index N), a directory (ImageFolderSource) or a
// video file (VideoFileSource). Throws InputError with one line for the user when the
// spec names nothing that exists ("no camera found at /dev/video2 ...", "no such file or
// folder"), and the errors of the source it opens.
std::unique_ptr<FrameSource> OpenFrameSource(const std::string& spec,
                                             const SourceOptions& options = {});

// The thermal camera (Y16, ThermalCameraOptions) at a device path or index.
std::unique_ptr<FrameSource> OpenThermalCamera(const std::string& spec);

}  // namespace handar
