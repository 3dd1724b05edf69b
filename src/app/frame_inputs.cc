#include "app/frame_inputs.h"

#include <filesystem>

#include "core/errors.h"
#include "io/image_folder_source.h"
#include "io/open_frame_source.h"
#include "io/video_capture_source.h"

namespace handar {

std::vector<std::string> ListImageFiles(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir + ": no such image folder");
  return ImageFolderSource(dir).files();
}

std::vector<std::string> ExpandImages(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& path : paths) {
    if (!std::filesystem::is_directory(path)) {
      files.push_back(path);
      continue;
    }
    for (std::string& file : ListImageFiles(path)) files.push_back(std::move(file));
  }
  return files;
}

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
