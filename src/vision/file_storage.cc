#include "vision/file_storage.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/errors.h"

namespace handar {
namespace {

bool AllFinite(const cv::Mat& m) { return cv::checkRange(m, true, nullptr, -1e12, 1e12); }

// Refuses what OpenCV 4.6's YAML reader does not return on (libFuzzer timeouts in
// tests/fuzz/camera_yaml/, contact_camera/, surface/): a document start "---" or a "%YAML"
// directive with more on its line ("--- a: 0\n 50\n-\n" loops for ever) or after the
// first document's start, and NUL bytes (the first
// timeout's file had both and hung in some runs only). OpenCV writes neither, and no hand-written
// text file has one.
void CheckYamlOpenCvCanRead(const std::string& text, const std::string& path,
                            const std::string& kind) {
  if (text.find('\0') != std::string::npos)
    throw InputError(path + ": holds a NUL byte, not a YAML/XML " + kind);
  size_t number = 1;
  for (size_t line = 0; line < text.size(); ++number) {
    const size_t end = std::min(text.find('\n', line), text.size());
    const auto refuse = [&](const std::string& what) {
      throw InputError(path + ": line " + std::to_string(number) + ": " + what +
                       " (OpenCV cannot read it)");
    };
    const bool directive = text.compare(line, 5, "%YAML") == 0;
    const bool document_start = text.compare(line, 3, "---") == 0;
    // One document: "%YAML:1.0" (or "%YAML 1.0") on line 1, "---" on line 1 or 2.
    if (directive && number != 1) refuse("a '%YAML' directive after the first line");
    if (document_start && number > 2) refuse("a second document start '---'");
    if (document_start && text.find_first_not_of(" \t\r", line + 3) < end)
      refuse("more after the document start '---'");
    if (directive) {
      const size_t version_end = text.find_first_not_of("0123456789.", line + 6);
      if (text.find_first_not_of(" \t\r", std::min(version_end, end)) < end)
        refuse("more after the '%YAML' directive");
    }
    line = end + 1;
  }
}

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
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw InputError(path + ": cannot read the " + kind);
  CheckYamlOpenCvCanRead(text, path, kind);
  const std::string not_storage = path + ": not an OpenCV FileStorage (YAML/XML) " + kind;
  try {
    fs->open(path, cv::FileStorage::READ);
  } catch (const std::exception&) {  // cv::Exception, and std::length_error from a bad node
    throw InputError(not_storage);
  }
  if (!fs->isOpened()) throw InputError(not_storage);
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
