// Background photos for synthetic scenes: `--background` takes photos and folders of
// photos alike (a pool), and every photo is checked before anything is rendered, so a
// bad file ends a run before it has written a frame.
#pragma once

#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handar {

// The photos named by `paths`: a file is itself, a folder its image files (sorted by
// name), in the order given; no paths: the bundled photos of assets/backgrounds. Every
// photo is decoded once; InputError names the first folder without images, the first
// file that is not a colour image, or a photo smaller than 64 px on a side.
std::vector<std::string> ResolveBackgrounds(const std::vector<std::string>& paths);

// A photo seen as a frame of `size`: a crop at `zoom` (at least 1) times the scale that
// just covers the frame, placed at (`fx`, `fy`) in [0, 1) of the room left on each axis,
// resized to `size` and, when `mirrored`, flipped left to right.
struct PhotoView {
  cv::Mat image;
  cv::Rect crop;  // of the photo
  bool mirrored = false;

  // A box of photo pixels in the view's pixels.
  cv::Rect2d PhotoToView(const cv::Rect2d& box) const;
  // Boxes of photo pixels (faces) in the view, those at least half inside it, clipped.
  std::vector<cv::Rect> BoxesInView(const std::vector<cv::Rect>& boxes) const;
};
PhotoView ViewPhoto(const cv::Mat& photo, cv::Size size, double zoom, double fx, double fy,
                    bool mirrored);

// The bundled photos of assets/backgrounds (paths), without checking them.
std::vector<std::string> BundledBackgrounds();

// The labelled faces of the pool's photos (assets/background_faces.tsv): boxes in photo
// pixels by file name. `path`: another table of the same format.
using FaceLabels = std::map<std::string, std::vector<cv::Rect>>;
FaceLabels LoadFaceLabels(const std::string& path = "");

}  // namespace handar
