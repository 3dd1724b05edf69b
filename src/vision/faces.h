// Faces never become hands (beyond 004): the user's own face is in view of a webcam almost
// always, and its skin joins the hand's region whenever the two touch in the image.
// OpenCV's cascade face detector (the frontal-face cascades Debian ships in opencv-data)
// runs on a small grey copy of the frame, in a sequence every `every_frames` frames (a
// face moves little in between); each face found is widened to the head and neck (an
// ellipse `grow_width` face widths wide, from `grow_up` face heights above the brow to
// `grow_height` below it) and those pixels leave the skin mask, so a hand that touches a face is cut
// from it and a face alone is never a hand. A face that is not found again within
// hold_frames frames is dropped.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/types.h"

namespace cv {
class CascadeClassifier;
}

namespace handar {

struct FaceParams {
  bool enabled = true;
  std::string cascade = "lbp_improved";  // one of Debian's frontal-face cascades (FacesCascadePath)
  int detect_width = 320;       // the frame is searched at this width (at most)
  double min_face = 0.07;       // smallest face, share of the frame's width
  double scale_step = 1.2;      // cascade pyramid step
  int min_neighbors = 4;        // overlapping detections that make a face
  int every_frames = 10;        // in sequences: the search runs every this many frames
  int hold_frames = 90;         // a face not found again for this long is dropped
  double grow_width = 1.8;      // the excluded ellipse, face widths
  double grow_height = 2.4;     // face heights, from the brow down past the chin
  double grow_up = 0.4;         // and above the brow (forehead, hair), face heights
  int hand_tips = 3;            // a "face" with this many fingertips of one hand is that hand

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("enabled", self.enabled, "remove faces (and the neck below them) from the skin mask");
    v("cascade", self.cascade, Choices{"lbp_improved", "lbp", "haar_default", "haar_alt2"},
      "OpenCV frontal-face cascade of package opencv-data");
    v("detect_width", self.detect_width, IntRange{32, 4096},
      "width the frame is searched at, px (smaller frames as they are)");
    v("min_face", self.min_face, RealRange{0.01, 1}, "smallest face, share of the frame width");
    v("scale_step", self.scale_step, RealRange{1.01, 2}, "cascade pyramid scale step");
    v("min_neighbors", self.min_neighbors, IntRange{0, 100},
      "overlapping detections a face needs");
    v("every_frames", self.every_frames, IntRange{1, 1000},
      "frames between face searches in a sequence");
    v("hold_frames", self.hold_frames, IntRange{1, 1000},
      "frames a face is kept without being found again");
    v("grow_width", self.grow_width, RealRange{0.5, 5}, "excluded ellipse width, face widths");
    v("grow_height", self.grow_height, RealRange{0.5, 5},
      "excluded ellipse height, face heights from the brow down");
    v("grow_up", self.grow_up, RealRange{0, 5},
      "how far the excluded ellipse reaches above the brow, face heights");
    v("hand_tips", self.hand_tips, IntRange{1, 5},
      "fingertips of one hand inside a detected face that make it that hand");
  }
};

// The file of a cascade name of FaceParams, in opencv-data's folders.
std::string FacesCascadePath(const std::string& name);

class FaceExcluder {
 public:
  // Throws InputError when enabled and the cascade cannot be loaded.
  explicit FaceExcluder(const FaceParams& params);
  ~FaceExcluder();
  FaceExcluder(const FaceExcluder&) = delete;
  FaceExcluder& operator=(const FaceExcluder&) = delete;

  // Finds the faces of `bgr` (CV_8UC3): at once for a single image (`sequence` false),
  // every every_frames frames in a sequence. A face found where one of `hands` (found
  // without the faces excluded, bgr's pixels) has hand_tips fingertips or more is that
  // hand. Returns how many faces are in use.
  int Observe(const cv::Mat& bgr, bool sequence, const std::vector<Hand>& hands);
  // Whether the next Observe() searches (else it only ages the faces it holds, and
  // `hands` may be empty).
  bool SearchDue(bool sequence) const {
    return params_.enabled && (!sequence || frame_ % params_.every_frames == 0);
  }
  // Zeroes the excluded pixels in `mask` (CV_8UC1, bgr's size).
  void Remove(cv::Mat* mask) const;

  // The faces in use, in frame pixels (the cascade's boxes).
  std::vector<cv::Rect> faces() const;
  const FaceParams& params() const { return params_; }

 private:
  struct Face {
    cv::Rect box;
    int age = 0;  // frames since it was last found
  };
  // found_: the cascade's faces of `bgr` that are not one of `hands`.
  void Detect(const cv::Mat& bgr, const std::vector<Hand>& hands);

  FaceParams params_;
  std::unique_ptr<cv::CascadeClassifier> cascade_;
  std::vector<Face> faces_;
  std::vector<cv::Rect> found_;
  cv::Mat grey_, small_;
  int frame_ = 0;
};

}  // namespace handar
