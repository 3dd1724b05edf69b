// Reading still images for the vision stages, with every way a file can be wrong
// turned into one clear InputError.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handar {

// Loads an 8-bit colour image as BGR (an alpha channel is dropped). Throws InputError
// naming the path when the file is missing, a directory, unreadable, not an image,
// empty, not 8-bit, or has a channel count other than 3 or 4.
cv::Mat LoadBgrImage(const std::string& path);

// The image files of `folder` (.png .jpg .jpeg .bmp .ppm .tif .tiff, any case), sorted by
// name; other files and subfolders are ignored. Throws InputError when `folder` is not a
// readable directory or holds no image file.
std::vector<std::string> ListImageFiles(const std::string& folder);

// Files as given; a folder stands for its image files (ListImageFiles), in place.
std::vector<std::string> ExpandImages(const std::vector<std::string>& paths);

// Checks an in-memory frame the same way (for frames from other sources).
void CheckBgrFrame(const cv::Mat& image, const std::string& what);

}  // namespace handar
