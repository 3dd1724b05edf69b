// Reading OpenCV FileStorage YAML files that users hand to handar -- camera models,
// surface files, camera-pair calibrations, contact-map cameras -- so that no file makes
// OpenCV hang, allocate without bound or assert: each problem is an InputError naming the file.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace handar {

// Opens a FileStorage YAML file for reading: the file is read once (at most 16 MiB), checked
// against the grammar of vision/file_storage_yaml.h (OpenCV's YAML reader does not return on
// some malformed files) and handed to OpenCV from memory. XML and JSON FileStorage files are
// refused. InputError naming the file (and the line, for a grammar error) when it is missing,
// a directory or not a regular file, outside the grammar, not readable by OpenCV, or its top
// level is not a map of named values; `kind` says what the file should be ("camera file").
void OpenFileStorage(const std::string& path, const std::string& kind, cv::FileStorage* fs);

// The matrix `key` of the map `map` as CV_64F, of at most 64x64 finite values (a larger
// header is refused before OpenCV allocates it). InputError naming `origin` and `key` when it
// is missing, not a matrix, too large or holds a NaN or infinite value.
cv::Mat ReadSmallMatrix(const cv::FileNode& map, const char* key, const std::string& origin);

}  // namespace handar
