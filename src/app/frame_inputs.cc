#include "app/frame_inputs.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/videoio.hpp>
#include <vector>

#include "core/errors.h"
#include "io/image_io.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

bool IsImageFile(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* known : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"})
    if (ext == known) return true;
  return false;
}

class ImageFolderSource : public FrameSource {
 public:
  ImageFolderSource(std::string dir, std::vector<std::string> files, double fps)
      : dir_(std::move(dir)), files_(std::move(files)), fps_(fps) {}
  bool Read(Frame& frame) override {
    if (next_ >= files_.size()) return false;
    frame.image = LoadBgrImage(files_[next_]);
    frame.index = static_cast<int64_t>(next_);
    frame.t = static_cast<double>(next_) / fps_;
    ++next_;
    return true;
  }
  std::string Name() const override {
    return next_ > 0 && next_ <= files_.size() ? files_[next_ - 1] : dir_;
  }

 private:
  std::string dir_;
  std::vector<std::string> files_;
  double fps_;
  size_t next_ = 0;
};

class VideoFileSource : public FrameSource {
 public:
  explicit VideoFileSource(const std::string& path) : path_(path) {
    if (!fs::is_regular_file(path)) throw InputError(path + ": no such video file");
    if (!capture_.open(path) || !capture_.isOpened())
      throw InputError(path + ": cannot be decoded as a video");
  }
  bool Read(Frame& frame) override {
    if (!capture_.read(frame.image) || frame.image.empty()) return false;
    CheckBgrFrame(frame.image, path_);
    frame.index = index_++;
    const double ms = capture_.get(cv::CAP_PROP_POS_MSEC);
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    frame.t = ms > 0 || frame.index == 0 ? ms / 1000.0
                                         : static_cast<double>(frame.index) / (fps > 0 ? fps : 30);
    return true;
  }
  std::string Name() const override { return path_; }

 private:
  std::string path_;
  cv::VideoCapture capture_;
  int64_t index_ = 0;
};

}  // namespace

std::vector<std::string> ListImageFiles(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir + ": no such image folder");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && IsImageFile(entry.path()))
      files.push_back(entry.path().string());
  if (files.empty()) throw InputError(dir + ": no image files in the folder");
  std::sort(files.begin(), files.end());
  return files;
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
  return std::make_unique<ImageFolderSource>(dir, ListImageFiles(dir), fps);
}

std::unique_ptr<FrameSource> OpenVideoFile(const std::string& path) {
  return std::make_unique<VideoFileSource>(path);
}

std::unique_ptr<FrameSource> OpenRecording(const std::string& images_dir,
                                           const std::string& video) {
  if (images_dir.empty() == video.empty())
    throw InputError("give exactly one of --images DIR and --video FILE");
  return images_dir.empty() ? OpenVideoFile(video) : OpenImageFolder(images_dir);
}

}  // namespace handar
