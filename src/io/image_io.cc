#include "io/image_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"

namespace handar {
namespace {

// A JPEG ends with the EOI marker (FF D9), a PNG with its IEND chunk; a file cut short
// lacks them. Checked before decoding, so the decoder never prints its own warnings.
bool LooksTruncated(const std::string& path, uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[8] = {};
  in.read(reinterpret_cast<char*>(head), sizeof(head));
  const bool jpeg = head[0] == 0xFF && head[1] == 0xD8;
  const bool png = head[0] == 0x89 && head[1] == 'P' && head[2] == 'N' && head[3] == 'G';
  if (!jpeg && !png) return false;
  const std::streamoff tail_size = static_cast<std::streamoff>(std::min<uintmax_t>(size, 64));
  std::string tail(static_cast<size_t>(tail_size), '\0');
  in.seekg(-tail_size, std::ios::end);
  in.read(tail.data(), tail_size);
  if (jpeg) return tail.find("\xFF\xD9") == std::string::npos;
  return tail.find("IEND") == std::string::npos;
}

bool IsImageFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* known : {".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".tif", ".tiff"})
    if (ext == known) return true;
  return false;
}

}  // namespace

std::vector<std::string> ListImageFiles(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder + ": no such folder");
  fs::directory_iterator it(folder, ec), end;
  if (ec) throw InputError(folder + ": cannot be read (" + ec.message() + ")");
  std::vector<std::string> files;
  for (; it != end; it.increment(ec)) {
    if (ec) throw InputError(folder + ": cannot be read (" + ec.message() + ")");
    if (!it->is_directory(ec) && IsImageFile(it->path())) files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(folder + ": no image files (.png, .jpg, ...) in the folder");
  return files;
}

std::vector<std::string> ExpandImages(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& path : paths) {
    std::error_code ec;
    if (!std::filesystem::is_directory(path, ec)) {
      files.push_back(path);
      continue;
    }
    for (std::string& file : ListImageFiles(path)) files.push_back(std::move(file));
  }
  return files;
}

cv::Mat LoadBgrImage(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw InputError(path + ": no such file");
  if (fs::is_directory(status)) throw InputError(path + ": is a directory, not an image");
  if (!std::ifstream(path, std::ios::binary).good()) throw InputError(path + ": cannot be read");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec || size == 0) throw InputError(path + ": empty file");
  if (LooksTruncated(path, size)) throw InputError(path + ": truncated image file");
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty())
    throw InputError(path + ": not a readable image (unknown format or truncated)");
  if (image.depth() != CV_8U)
    throw InputError(path + ": " + std::to_string(8 * image.elemSize1()) +
                     "-bit image, expected 8-bit colour");
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  CheckBgrFrame(image, path);
  return image;
}

void CheckBgrFrame(const cv::Mat& image, const std::string& what) {
  if (image.empty()) throw InputError(what + ": empty image");
  if (image.depth() != CV_8U) throw InputError(what + ": expected an 8-bit image");
  if (image.channels() != 3)
    throw InputError(what + ": " + std::to_string(image.channels()) +
                     " channel(s), expected a colour (BGR) image");
}

}  // namespace handar
