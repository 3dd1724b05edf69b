#include "synth/background_pool.h"

#include "core/errors.h"
#include "core/paths.h"
#include "io/image_io.h"

namespace handar {

// Real photos; the first three hold large regions the static skin box takes for skin
// (beige walls, brick), the last two none (tests/synth measures the hand stages on these).
std::vector<std::string> BundledBackgrounds() {
  std::vector<std::string> files;
  for (const char* name :
       {"home.jpg", "building.jpg", "leuven.jpg", "board.jpg", "starry_night.jpg"})
    files.push_back(DataPath(std::string("assets/backgrounds/") + name));
  return files;
}

std::vector<std::string> ResolveBackgrounds(const std::vector<std::string>& paths) {
  if (paths.empty()) return BundledBackgrounds();
  const std::vector<std::string> photos = ExpandImages(paths);
  for (const std::string& photo : photos) {
    const cv::Mat image = LoadBgrImage(photo);
    if (image.cols < 64 || image.rows < 64)
      throw InputError(photo + ": " + std::to_string(image.cols) + "x" +
                       std::to_string(image.rows) +
                       " is too small for a background (64x64 at least)");
  }
  return photos;
}

}  // namespace handar
