#include "io/image_folder_source.h"

#include "core/errors.h"
#include "io/image_io.h"

namespace handar {

ImageFolderSource::ImageFolderSource(const std::string& folder, double fps)
    : folder_(folder), fps_(fps > 0 ? fps : 30) {
  files_ = ListImageFiles(folder);
}

bool ImageFolderSource::Read(Frame& frame) {
  if (next_ >= files_.size()) return false;
  frame.image = LoadBgrImage(files_[next_]);
  frame.index = static_cast<int64_t>(next_);
  frame.t = static_cast<double>(next_) / fps_;
  ++next_;
  return true;
}

std::string ImageFolderSource::Describe() const {
  return folder_ + ": " + std::to_string(files_.size()) + " images";
}

}  // namespace handar
