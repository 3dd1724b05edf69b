#include "synth/background_pool.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <utility>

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

PhotoView ViewPhoto(const cv::Mat& photo, cv::Size size, double zoom, double fx, double fy,
                    bool mirrored) {
  const double w = size.width, h = size.height;
  const double scale = std::max(w / photo.cols, h / photo.rows) * zoom;
  const double crop_w = w / scale, crop_h = h / scale;
  const double x0 = std::max(0.0, photo.cols - crop_w) * fx;
  const double y0 = std::max(0.0, photo.rows - crop_h) * fy;
  const cv::Rect crop(static_cast<int>(x0), static_cast<int>(y0),
                      std::min(photo.cols, static_cast<int>(std::ceil(crop_w))),
                      std::min(photo.rows, static_cast<int>(std::ceil(crop_h))));
  PhotoView view;
  view.crop = crop & cv::Rect(0, 0, photo.cols, photo.rows);
  cv::resize(photo(view.crop), view.image, size, 0, 0, cv::INTER_AREA);
  view.mirrored = mirrored;
  if (mirrored) cv::flip(view.image, view.image, 1);
  return view;
}

cv::Rect2d PhotoView::PhotoToView(const cv::Rect2d& box) const {
  // Edges of pixels scale with the resize: x -> (x - crop.x) * width / crop.width.
  const double sx = static_cast<double>(image.cols) / crop.width;
  const double sy = static_cast<double>(image.rows) / crop.height;
  double x0 = (box.x - crop.x) * sx, x1 = (box.x + box.width - crop.x) * sx;
  const double y0 = (box.y - crop.y) * sy;
  if (mirrored) std::tie(x0, x1) = std::pair(image.cols - x1, image.cols - x0);
  return {x0, y0, x1 - x0, box.height * sy};
}

std::vector<cv::Rect> PhotoView::BoxesInView(const std::vector<cv::Rect>& boxes) const {
  std::vector<cv::Rect> inside_view;
  const cv::Rect2d view(0, 0, image.cols, image.rows);
  for (const cv::Rect& photo_box : boxes) {
    const cv::Rect2d box = PhotoToView(photo_box);
    const cv::Rect2d inside = box & view;
    if (inside.area() >= 0.5 * box.area()) inside_view.push_back(inside);
  }
  return inside_view;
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
