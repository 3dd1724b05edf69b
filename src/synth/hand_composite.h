// Real hands over real rooms: the hands of the sign-digit photos (a hand and forearm on a
// plain grey wall, tests/data/sign-digits) cut out by their colour and pasted over
// background photos at a drawn size, roll, place, brightness and side, with the pasted
// mask and the digit's extended-finger count as ground truth (docs/vision.md).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handar {

// Extended fingers of a sign digit: d for d <= 5, three for 6-9 (whose thumb touches a
// finger). The ground truth of the sign-digit photos (`make eval`) and of the composites.
inline int ExtendedFingersOfDigit(int digit) { return digit <= 5 ? digit : 3; }

// One hand cut from its photo: the photo, the hand's mask (0/255, the forearm leaving the
// photo's bottom edge) and how many fingers it holds out.
struct HandCutout {
  std::string name;  // the photo's path
  cv::Mat bgr, mask;
  int fingers = 0;
  int arm_left = 0, arm_right = 0;  // the mask's first and last pixel on the bottom row
};

// The hand of a photo of one hand on a plain, unsaturated wall: pixels whose chrominance
// lies farther than `chroma_distance` levels from the wall's (the median of the top and
// side borders), cleaned, the largest region touching the bottom edge, its holes filled.
// An empty mask when there is none, or when it covers more than 70 % of the photo.
cv::Mat CutOutHandMask(const cv::Mat& bgr, double chroma_distance = 9);

// Every photo under root/<digit>/ (digits 0-9, sorted by name) whose hand cuts out, with
// ExtendedFingersOfDigit's count. InputError when root holds no photo at all.
std::vector<HandCutout> LoadSignDigitHands(const std::string& root);

// How a hand is pasted: its height (the cutout's mask from its top to the frame's bottom
// edge) as a share of the frame's height, the roll about the forearm's exit, the
// brightness gain, and the photo's crop (as SceneGenerator draws it).
struct CompositeParams {
  cv::Size frame{640, 480};
  double min_height = 0.45, max_height = 0.8;
  double max_roll_deg = 30;
  double min_gain = 0.6, max_gain = 1.3;
};

struct HandComposite {
  cv::Mat bgr;   // the frame
  cv::Mat mask;  // the pasted hand, 0/255
  int fingers = 0;
  bool mirrored = false;  // the hand flipped left to right (the other hand's side)
  std::vector<cv::Rect> faces;  // `faces` of the photo, in the frame (at least half inside)
};

// The hand pasted over the photo, every draw a hash of `seed`: the photo cropped at 1-1.6
// times its covering scale and mirrored half of the time, the hand mirrored half of the
// time, its forearm leaving the frame's bottom edge between 25 % and 75 % of the width.
// `faces`: boxes of photo pixels carried into the frame.
HandComposite ComposeHand(const HandCutout& hand, const cv::Mat& photo,
                          const std::vector<cv::Rect>& faces, const CompositeParams& params,
                          uint64_t seed);

}  // namespace handar
