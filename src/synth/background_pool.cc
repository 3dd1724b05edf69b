#include "synth/background_pool.h"

#include <fstream>
#include <sstream>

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

FaceLabels LoadFaceLabels(const std::string& path) {
  const std::string file = path.empty() ? DataPath("assets/background_faces.tsv") : path;
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot read the face labels");
  FaceLabels labels;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const size_t tab = line.find('\t');
    std::istringstream boxes(tab == std::string::npos ? "" : line.substr(tab + 1));
    std::vector<cv::Rect>& faces = labels[line.substr(0, tab)];
    for (std::string box; boxes >> box;) {
      cv::Rect r;
      char c1 = 0, c2 = 0, c3 = 0;
      std::istringstream fields(box);
      if (!(fields >> r.x >> c1 >> r.y >> c2 >> r.width >> c3 >> r.height) || c1 != ',' ||
          c2 != ',' || c3 != ',' || r.width <= 0 || r.height <= 0)
        throw InputError(file + ":" + std::to_string(number) + ": a face is x,y,width,height (got '" +
                         box + "')");
      faces.push_back(r);
    }
    if (faces.empty())
      throw InputError(file + ":" + std::to_string(number) + ": a photo without faces");
  }
  return labels;
}

}  // namespace handar
