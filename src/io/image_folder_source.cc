#include "io/image_folder_source.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/errors.h"
#include "io/image_io.h"

namespace handar {
namespace {

bool IsImageFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* known : {".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".tif", ".tiff"})
    if (ext == known) return true;
  return false;
}

}  // namespace

ImageFolderSource::ImageFolderSource(const std::string& folder, double fps)
    : folder_(folder), fps_(fps > 0 ? fps : 30) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder + ": no such folder");
  fs::directory_iterator it(folder, ec), end;
  if (ec) throw InputError(folder + ": cannot be read (" + ec.message() + ")");
  for (; it != end; it.increment(ec)) {
    if (ec) throw InputError(folder + ": cannot be read (" + ec.message() + ")");
    if (!it->is_directory(ec) && IsImageFile(it->path())) files_.push_back(it->path().string());
  }
  std::sort(files_.begin(), files_.end());
  if (files_.empty()) throw InputError(folder + ": no image files (.png, .jpg, ...) in the folder");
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
