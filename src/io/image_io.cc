#include "io/image_io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>

#include "core/errors.h"

namespace handar {

cv::Mat LoadBgrImage(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw InputError(path + ": no such file");
  if (fs::is_directory(status)) throw InputError(path + ": is a directory, not an image");
  if (!std::ifstream(path, std::ios::binary).good()) throw InputError(path + ": cannot be read");
  if (fs::file_size(path, ec) == 0) throw InputError(path + ": empty file");
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) throw InputError(path + ": not a readable image (unknown format or truncated)");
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
