#include "vision/file_storage.h"

#include <array>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "vision/file_storage_yaml.h"

namespace handar {
namespace {

constexpr size_t kMaxFileBytes = size_t{16} << 20;

bool AllFinite(const cv::Mat& m) { return cv::checkRange(m, true, nullptr, -1e12, 1e12); }

}  // namespace

void OpenFileStorage(const std::string& path, const std::string& kind, cv::FileStorage* fs) {
  // The non-throwing status: a name too long to look up is "no such file", not a
  // filesystem_error (libFuzzer found that through a surface file's `mesh:`).
  std::error_code ignored;
  const std::filesystem::file_status status = std::filesystem::status(path, ignored);
  if (!std::filesystem::exists(status)) throw InputError(path + ": no such " + kind);
  if (std::filesystem::is_directory(status)) throw InputError(path + ": is a directory");
  // A FIFO or device would block or never end.
  if (!std::filesystem::is_regular_file(status)) throw InputError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the " + kind);
  std::string text;
  std::array<char, 1 << 16> chunk;
  while (text.size() <= kMaxFileBytes && (in.read(chunk.data(), chunk.size()) || in.gcount() > 0))
    text.append(chunk.data(), static_cast<size_t>(in.gcount()));
  // The largest file of ours is a few kilobytes (a calibration with its extrinsics).
  if (text.size() > kMaxFileBytes) throw InputError(path + ": larger than 16 MiB, not a " + kind);
  if (in.bad()) throw InputError(path + ": cannot read the " + kind);
  // OpenCV's YAML reader loops for ever on some malformed files: it reads only text that
  // passed the strict grammar, from memory (the file is read once).
  CheckFileStorageYaml(text, path);
  try {
    fs->open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const std::exception&) {  // cv::Exception, and std::length_error from a bad node
    throw InputError(path + ": not a " + kind + " OpenCV can read");
  }
  if (!fs->isOpened()) throw InputError(path + ": not a " + kind + " OpenCV can read");
  // The top level must be a map of named values (OpenCV asserts on lookups otherwise).
  if (!fs->root().isMap()) throw InputError(path + ": not a " + kind + " (no named values)");
}

cv::Mat ReadSmallMatrix(const cv::FileNode& map, const char* key, const std::string& origin) {
  const cv::FileNode node = map[key];
  if (node.empty()) throw InputError(origin + ": has no '" + key + "'");
  // The matrices here are 3x3 or at most 14 values: a larger header is not one of ours
  // (and must not make OpenCV allocate it).
  if (!node.isMap()) throw InputError(origin + ": '" + key + "' is not an OpenCV matrix");
  const cv::FileNode rows = node["rows"], cols = node["cols"];
  const auto small = [](const cv::FileNode& n) {
    return n.isInt() && static_cast<int>(n) >= 1 && static_cast<int>(n) <= 64;
  };
  if (!small(rows) || !small(cols))
    throw InputError(origin + ": '" + key + "' needs integer rows and cols of at most 64");
  cv::Mat m;
  try {
    node >> m;
  } catch (const std::exception&) {  // cv::Exception, and std::length_error from a bad node
    throw InputError(origin + ": '" + key + "' is not an OpenCV matrix");
  }
  if (m.empty()) throw InputError(origin + ": '" + key + "' is not an OpenCV matrix");
  m.convertTo(m, CV_64F);
  if (!AllFinite(m)) throw InputError(origin + ": '" + key + "' holds a NaN or infinite value");
  return m;
}

}  // namespace handar
