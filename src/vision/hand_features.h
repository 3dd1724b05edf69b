// Hand features of one image: skin mask → hand regions with palm centre → fingertips →
// finger names and handedness. The single-image chain of 004 sections 3.1-3.2, shared
// by `handar detect`, the benchmarks and the live pipeline (which adds tracking). Each
// hand's fingertips are found twice: with the wrist cone of the marker hand, whose
// fingers never point back toward the forearm, and with the narrower cone of a gesture,
// where a thumb held up beside the rising forearm may.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/types.h"
#include "vision/faces.h"
#include "vision/finger_identity.h"
#include "vision/fingertips.h"
#include "vision/hand_colour.h"
#include "vision/hand_extractor.h"
#include "vision/hand_map.h"
#include "vision/skin_segmenter.h"
#include "vision/still_background.h"
#include "vision/upsample.h"

namespace handar {

struct HandFeatureParams {
  SkinParams skin;
  StillBackgroundParams background;
  HandColourParams colour;
  FaceParams faces;
  HandMapParams map;
  HandExtractorParams hands;
  FingertipParams fingertips;
  FingerIdentityParams identity;
  // Images with fewer lines than this are upsampled first: a 100x100 photo has
  // fingers a few pixels wide, too thin for contour curvature.
  int min_working_rows = 240;
  // Hand::gesture_fingertips: the fingertips' wrist cone narrowed to this angle. A thumb
  // up seen beside the forearm points about 50 degrees from the wrist direction.
  double gesture_wrist_exclusion_deg = 45;

  // The chain's own field; the stages' Params are sections of their own.
  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("min_working_rows", self.min_working_rows, IntRange{1, 4096},
      "smaller images are upsampled to at least this many lines");
    v("gesture_wrist_exclusion_deg", self.gesture_wrist_exclusion_deg, RealRange{0, 180},
      "cone around the wrist direction without fingers when a gesture's fingers are counted");
  }
};

class HandFeatureExtractor {
 public:
  explicit HandFeatureExtractor(const HandFeatureParams& params);

  // bgr: CV_8UC3. hands: coordinates in the input image's pixels. `sequence`: bgr is the
  // next frame of a still camera's recording, whose learned background leaves the skin
  // mask (vision/still_background); false for unrelated images.
  void Process(const cv::Mat& bgr, std::vector<Hand>* hands, bool sequence = false);

  // The hand `index` of the last Process() (a sequence's frame) is confirmed: its five
  // fingertips agree with the hand model. Its colour is learned (vision/hand_colour).
  void ConfirmHand(int index);

  // How deep inside its region each point of hand `index` of the last Process() lies,
  // in the input image's pixels (vision/hand_extractor's distance transform).
  RegionDepth Depth(int index) const;

  const cv::Mat& mask() const { return mask_; }  // skin mask at working resolution
  double working_scale() const { return scale_; }
  SkinSegmenter& segmenter() { return segmenter_; }
  const StillBackground& background() const { return background_; }
  const HandColour& colour() const { return colour_; }
  const FaceExcluder& faces() const { return faces_; }

 private:
  // Hand regions, fingertips and finger names from mask_, in `input`'s pixels.
  void FindHands(const cv::Mat& input, std::vector<Hand>* hands);
  void ToInputCoordinates(Hand* hand) const;
  // The skin of mask_ that is no hand: the learned still background (when `background`)
  // and the faces.
  void RemoveNotHands(bool background);
  // A hand of an earlier frame of the sequence that looked whole, at working resolution.
  struct KnownHand {
    cv::Point2f palm;
    float radius = 0;
    double area = 0;
    int age = 0;  // frames since it was seen whole
    bool cut = false;  // its last frame kept the cut: it is cut again, so a still hand
                       // keeps one outline
  };
  // The region of this frame that holds a known hand's palm, before the cut.
  struct JoinedHand {
    KnownHand known;
    cv::Rect box;
    double area = 0;
    int fingers = 0;  // extended
  };
  // The edge cut (skin.edge_cut_area): mask_ cut along luminance edges, regions larger
  // than `too_big` px dropped, the hands kept closed and grown back to their outline;
  // hands found. Undone when the largest hand keeps skin.edge_undo_share of the region.
  // With `joined`, the cut is kept when the piece at the known palm has
  // skin.edge_memory_keep of the known area and more extended fingers than the region had,
  // or the region was skin.edge_memory_joined times that area; it is undone otherwise.
  // Without `whole_frame` only joined->box is cut.
  void CutFromSurroundings(const cv::Mat& input, double too_big, const JoinedHand* joined,
                           bool whole_frame, std::vector<Hand>* hands);
  // The known hands age; the hands that look whole now are known.
  void RememberHands(const std::vector<Hand>& hands, double too_big);

  HandFeatureParams params_;
  SkinSegmenter segmenter_;
  StillBackground background_;
  HandColour colour_;
  FaceExcluder faces_;
  HandMap map_;
  HandExtractor extractor_;
  FingertipDetector fingertips_, gesture_fingertips_;
  FingerIdentifier identifier_;
  LinearUpsampler upsampler_;
  cv::Mat working_, mask_, core_, hand_map_;
  cv::Mat input_;                 // the last sequence frame's working image (a header)
  const std::vector<Hand>* hands_ = nullptr;  // its hands, in the input's pixels
  std::vector<cv::Point> offsets_;            // where their regions lie in input_
  cv::Mat uncut_, grown_storage_, scratch_, recut_region_;  // the edge cut
  std::vector<KnownHand> known_;
  bool known_cut_ = false;  // this frame kept the cut of a known hand
  double scale_ = 1;
};

}  // namespace handar
