// Per-frame data that travels between the vision stages. Image-space features use
// OpenCV's pixel types (they come from and go back to OpenCV calls); 3D geometry in
// later stages uses Eigen.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string_view>
#include <vector>

namespace handar {

enum class HandSide { kUnknown, kLeft, kRight };
std::string_view HandSideName(HandSide side);

// Finger names in the thumb→little order used everywhere in handar.
enum class Finger : int { kUnknown = -1, kThumb = 0, kIndex, kMiddle, kRing, kLittle };
inline constexpr std::array<std::string_view, 5> kFingerNames = {"thumb", "index", "middle", "ring",
                                                                 "little"};

// More candidate tips than this in one hand are noise; the farthest from the palm are kept.
inline constexpr int kMaxFingertips = 8;

struct Fingertip {
  cv::Point2f position;   // sub-pixel tip, input-image pixels
  cv::Point2f direction;  // unit vector from the finger's base toward the tip
  int contour_index = 0;  // index of the tip's contour point
  float width = 0;        // finger width near the tip, pixels
  bool near_border = false;  // within a finger width of the image border (maybe cut by it)
  Finger finger = Finger::kUnknown;
  int id = -1;  // stable tracking id, -1 before tracking
};

struct Hand {
  std::vector<cv::Point> contour;  // outer boundary, counter-clockwise in image coordinates
  cv::Rect bbox;
  double area = 0;  // pixels inside the contour
  cv::Point2f palm_center;
  float palm_radius = 0;              // distance-transform maximum (eq. 3)
  cv::Point2f wrist_direction;        // unit vector from the palm centre toward the wrist
  std::vector<Fingertip> fingertips;  // extended fingers, thumb→little once identified
  // The extended fingers as a gesture counts them: found with the gesture hand's
  // narrower wrist cone, which also admits a thumb held up beside the forearm.
  std::vector<Fingertip> gesture_fingertips;
  // Fingers the image border cuts: they leave the frame, so their tips are not seen and
  // are not among `fingertips` (vision/fingertips). cut_finger_ends[i] is where finger i
  // meets the border.
  int cut_fingers = 0;
  std::array<cv::Point2f, 5> cut_finger_ends{};
  HandSide side = HandSide::kUnknown;
  float side_confidence = 0;  // 0 = a guess, 1 = certain
};

// How deep inside a hand's region a point lies: the region's distance transform (to the
// nearest pixel outside it), sampled on a grid of `cell`-pixel cells. An image point p
// falls in cell (p - origin) / cell; a cell's value times `cell` is the distance in
// pixels. `distance` shares the extractor's buffer: valid until its next frame.
struct RegionDepth {
  cv::Mat distance;  // CV_32FC1; empty: unknown
  cv::Point2f origin;
  float cell = 1;
  // The depth at `p` in pixels (nearest cell; 0 outside the grid or when unknown).
  float At(cv::Point2f p) const;
};

// The hand's extended fingers as a count: the tips seen and the fingers the border cuts.
inline int ExtendedFingers(const Hand& hand) {
  return static_cast<int>(hand.fingertips.size()) + hand.cut_fingers;
}

}  // namespace handar
