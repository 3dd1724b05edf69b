// Finger identity and handedness. Tips are ordered by their angle about the palm
// centre, measured from the hand's up direction (away from the wrist); the thumb is the
// end finger set apart by an angular gap whose tip stays low (near the palm centre's
// height, where the other fingertips reach far above it); the other fingers take the names whose
// typical angles fit them in order. The thumb's side gives handedness, given whether the palm faces
// the camera and whether the image is mirrored. With two hands in a frame they are told apart
// together: the surer hand decides, and without any thumb their image positions do. Beyond
// the paper: of five tips, the thumb is the wider end finger when one end is at least
// thumb_width_ratio times as wide as the other (a thumb is about 1.4 times as wide as a
// little finger), whatever the gaps: a foreshortened or hanging hand can open a wider gap
// beside its little finger than beside its thumb. Palms smaller than
// thumb_width_min_radius px have fingers too few pixels wide for that, and a finger within
// a finger width of the image border may be cut by it: its width tells nothing.
#pragma once

#include <string>
#include <vector>

#include "core/params.h"
#include "core/types.h"

namespace handar {

struct FingerIdentityParams {
  bool palm_faces_camera = true;    // the hands show their palms to the camera
  bool mirrored = false;            // the image is mirrored (a selfie view)
  double thumb_min_gap_deg = 24;    // least angular gap that sets the thumb apart
  double thumb_min_angle_deg = 45;  // a lone finger this far from "up" is the thumb
  double thumb_max_height = 0.5;    // thumb tip height over the palm centre / highest tip's
  double thumb_side_height = 0.6;   // ... or this, when thumb_min_angle_deg to the side
  double thumb_width_ratio = 1.15;  // of five tips, an end this much wider is the thumb (0: off)
  double thumb_width_min_radius = 20;  // ... on a palm at least this wide (radius, px)
  std::string left_hand_image_side = "right";  // where the left hand is when no thumb tells

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("palm_faces_camera", self.palm_faces_camera, "palms face the camera (else backs)");
    v("mirrored", self.mirrored, "images are mirrored left to right");
    v("thumb_min_gap_deg", self.thumb_min_gap_deg, RealRange{0, 180},
      "angular gap that sets the thumb apart from the index");
    v("thumb_min_angle_deg", self.thumb_min_angle_deg, RealRange{0, 180},
      "angle from the hand axis that makes a lone finger the thumb");
    v("thumb_max_height", self.thumb_max_height, RealRange{0, 1},
      "highest thumb tip, as a fraction of the highest fingertip's height over the palm");
    v("thumb_side_height", self.thumb_side_height, RealRange{0, 1},
      "the same for a thumb far to the side");
    v("thumb_width_ratio", self.thumb_width_ratio, RealRange{0, 10},
      "of five tips, an end finger this many times as wide as the other end is the thumb (0: off)");
    v("thumb_width_min_radius", self.thumb_width_min_radius, RealRange{0, 1000},
      "least palm radius (px) at which finger widths are measured finely enough to name the thumb");
    v("left_hand_image_side", self.left_hand_image_side, Choices{"left", "right"},
      "image side of the left hand of two when no thumb is seen");
  }
};

class FingerIdentifier {
 public:
  explicit FingerIdentifier(const FingerIdentityParams& params);

  // Orders each hand's fingertips thumb→little (of more than five, the five of least
  // angular span about the palm centre are kept), names them when the thumb is found,
  // and sets side and side_confidence on every hand.
  void Process(std::vector<Hand>* hands) const;

  // One hand: order and name `tips` (its fingertips, or its gesture fingertips); returns
  // the signed lateral position of the thumb (>0 right of the hand axis in the image), 0
  // when no thumb is found.
  float IdentifyFingers(const Hand& hand, std::vector<Fingertip>* tips) const;

 private:
  // Which end of the angle-sorted tips is the thumb: 0 the first, 1 the last, -1 none.
  // `width`: each tip's finger width (nullptr or 0: not measured).
  int FindThumbEnd(const float* angle, const float* height, const float* width, const int* order,
                   int n) const;
  HandSide SideFromThumb(float thumb_lateral) const;
  FingerIdentityParams params_;
};

}  // namespace handar
