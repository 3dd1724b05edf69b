// A folder of still images read as a video: files sorted by name, one frame each, times
// index / fps.
#pragma once

#include <string>
#include <vector>

#include "io/frame_source.h"

namespace handar {

class ImageFolderSource : public FrameSource {
 public:
  // Throws InputError when `folder` is not a readable directory or holds no image files
  // (.png .jpg .jpeg .bmp .ppm .tif .tiff, any case); other files are ignored.
  explicit ImageFolderSource(const std::string& folder, double fps = 30);
  // Throws InputError naming the file when an image cannot be read (io/image_io.h).
  bool Read(Frame& frame) override;
  std::string Name() const override { return folder_; }
  std::string Describe() const override;
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::string folder_;
  std::vector<std::string> files_;
  double fps_;
  size_t next_ = 0;
};

}  // namespace handar
