#include "io/open_frame_source.h"

#include <filesystem>

#include "core/errors.h"
#include "io/image_folder_source.h"
#include "io/video_capture_source.h"

namespace handar {

std::unique_ptr<FrameSource> OpenFrameSource(const std::string& spec,
                                             const SourceOptions& options) {
  if (spec.empty()) throw InputError("no input given (a camera, a video file or a folder)");
  const std::string camera = CameraPathOfSpec(spec);
  if (!camera.empty()) return OpenCameraSource(camera, options.camera);
  std::error_code ec;
  const auto status = std::filesystem::status(spec, ec);
  if (!std::filesystem::exists(status)) throw InputError(spec + ": no such file or folder");
  if (std::filesystem::is_directory(status))
    return std::make_unique<ImageFolderSource>(spec, options.folder_fps);
  return std::make_unique<VideoFileSource>(spec);
}

std::unique_ptr<FrameSource> OpenThermalCamera(const std::string& spec) {
  const std::string camera = CameraPathOfSpec(spec);
  if (camera.empty())
    throw InputError(spec + " is not a thermal camera (expected /dev/videoN or an index)");
  return OpenCameraSource(camera, ThermalCameraOptions());
}

}  // namespace handar
