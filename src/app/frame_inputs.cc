#include "app/frame_inputs.h"

#include <filesystem>

#include "core/errors.h"
#include "io/image_folder_source.h"
#include "io/open_frame_source.h"
#include "io/video_capture_source.h"

namespace handar {

std::unique_ptr<FrameSource> OpenImageFolder(const std::string& dir, double fps) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir + ": no such image folder");
  return std::make_unique<ImageFolderSource>(dir, fps);
}

std::unique_ptr<FrameSource> OpenVideoFile(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": no such video file");
  return std::make_unique<VideoFileSource>(path);
}

std::unique_ptr<FrameSource> OpenRecording(const std::string& images_dir,
                                           const std::string& video) {
  if (images_dir.empty() == video.empty())
    throw InputError("give exactly one of --images DIR and --video FILE");
  return images_dir.empty() ? OpenVideoFile(video) : OpenImageFolder(images_dir);
}

}  // namespace handar
