#include "vision/hand_features.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "core/image_buffer.h"
#include "vision/square_morphology.h"

namespace handar {
namespace {

constexpr int kFingers = 5;  // a hand's

FingertipParams GestureFingertipParams(const HandFeatureParams& params) {
  FingertipParams gesture = params.fingertips;
  gesture.wrist_exclusion_deg = params.gesture_wrist_exclusion_deg;
  gesture.keep_cut_fingers = true;
  return gesture;
}

}  // namespace

HandFeatureExtractor::HandFeatureExtractor(const HandFeatureParams& params)
    : params_(params),
      segmenter_(params.skin),
      background_(params.background),
      colour_(params.colour, {params.skin.cb_min, params.skin.cb_max, params.skin.cr_min,
                              params.skin.cr_max}),
      faces_(params.faces),
      map_(params.map),
      extractor_(params.hands),
      fingertips_(params.fingertips),
      gesture_fingertips_(GestureFingertipParams(params)),
      identifier_(params.identity) {
  known_.reserve(static_cast<size_t>(params.hands.max_hands));
}

void HandFeatureExtractor::Process(const cv::Mat& bgr, std::vector<Hand>* hands, bool sequence) {
  CV_Assert(bgr.type() == CV_8UC3 && !bgr.empty());
  const cv::Mat* input = &bgr;
  scale_ = 1;
  if (bgr.rows < params_.min_working_rows) {
    const int factor = (params_.min_working_rows + bgr.rows - 1) / bgr.rows;
    scale_ = factor;
    upsampler_.Process(bgr, factor, &working_);
    input = &working_;
  }
  const bool learn = sequence && params_.background.enabled;
  const bool colour = sequence && params_.colour.enabled;
  if (colour) colour_.Tick();
  segmenter_.UseTable(colour && colour_.learned() ? &colour_.table() : nullptr, colour_.bounds());
  if (learn) background_.Observe(*input);
  segmenter_.Process(*input, &mask_);
  // The hand map gates the colour: a skin region mostly outside it keeps only its part in it.
  if (map_.enabled()) {
    map_.Process(*input, &hand_map_);
    map_.Gate(hand_map_, &mask_);
  }
  // Between searches the faces held leave the mask at once; a search needs the hands
  // found without them: a face where a hand shows its fingers is that hand (spread fingers
  // look like a face to the cascade), and the other faces leave the mask after it.
  const bool search = faces_.SearchDue(sequence);
  if (!search) faces_.Observe(*input, sequence, {});
  RemoveNotHands(learn);
  FindHands(*input, hands);
  if (search && faces_.Observe(*input, sequence, *hands) > 0) {
    faces_.Remove(&mask_);
    FindHands(*input, hands);
  }
  // A pale hand grows into the Cr levels below the box, and the hands are found again.
  bool grown = false;
  const int growable = segmenter_.params().pale_extension > 0 ? static_cast<int>(hands->size()) : 0;
  for (int i = 0; i < growable; ++i) {
    const Hand& hand = (*hands)[i];
    const int margin =
        static_cast<int>(std::ceil(segmenter_.params().pale_reach * hand.palm_radius));
    const cv::Rect reach(hand.bbox.x - margin, hand.bbox.y - margin, hand.bbox.width + 2 * margin,
                         hand.bbox.height + 2 * margin);
    const cv::Point seed(cvRound(hand.palm_center.x), cvRound(hand.palm_center.y));
    const int near = static_cast<int>(std::ceil(segmenter_.params().pale_near * hand.palm_radius));
    grown |= segmenter_.GrowPaleHand(*input, extractor_.region(i), hand.bbox.tl() - cv::Point(1, 1),
                                     seed, reach, near, &mask_);
  }
  if (grown) {
    if (map_.enabled()) map_.Gate(hand_map_, &mask_);
    RemoveNotHands(learn);
    FindHands(*input, hands);
  }
  // The bright bound, when it waits for a pale hand: the frame again with it when the
  // largest hand is pale (both hands share a skin tone; a smaller region may be a patch
  // of background at the box's edge).
  if (segmenter_.bright_gated() && !hands->empty() &&
      segmenter_.BrightEdgeShare(*input, extractor_.region(0),
                                 hands->front().bbox.tl() - cv::Point(1, 1)) >=
          segmenter_.params().bright_pale_fraction) {
    segmenter_.ProcessBright(*input, &mask_);
    if (map_.enabled()) map_.Gate(hand_map_, &mask_);
    RemoveNotHands(learn);
    FindHands(*input, hands);
  }
  // A region larger than edge_cut_area of the frame (never, at 1) may be a hand joined to
  // skin-coloured surroundings; larger than edge_drop_area after the cut, it is them.
  const SkinParams& skin = segmenter_.params();
  const double gate = skin.edge_cut_area * static_cast<double>(input->total());
  const double too_big =
      std::max(skin.edge_cut_area, skin.edge_drop_area) * static_cast<double>(input->total());
  // A known hand whose region grew is joined to something, whatever the region's size.
  // A region that shows all five fingers and is not clearly more than the hand could only
  // be cut along its creases (CutFromSurroundings would undo it): it is not cut.
  std::optional<JoinedHand> joined;
  if (sequence && skin.edge_memory_frames > 0)
    for (const Hand& hand : *hands)
      for (const KnownHand& known : known_)
        if (!joined && (known.cut || hand.area > skin.edge_memory_grow * known.area) &&
            cv::pointPolygonTest(hand.contour, known.palm, false) >= 0)
          joined = JoinedHand{known, hand.bbox, hand.area, ExtendedFingers(hand)};
  const bool looks_whole = joined && joined->fingers >= kFingers &&
                           joined->area <= skin.edge_memory_joined * joined->known.area;
  known_cut_ = false;
  if (!hands->empty() && (hands->front().area > gate || (joined && !looks_whole)))
    CutFromSurroundings(*input, too_big, joined ? &*joined : nullptr,
                        hands->front().area > gate, hands);
  if (sequence && skin.edge_memory_frames > 0) RememberHands(*hands, too_big);
  if (segmenter_.params().adaptive && !hands->empty()) {
    // The confident core: well inside the palm, away from edges and shadows.
    extractor_.CoreMask(0, 0.5, hands->front().palm_radius, &core_);
    segmenter_.Adapt(*input, core_, hands->front().bbox.tl() - cv::Point(1, 1));
  }
  if (learn) {
    // Hands still joined to their surroundings are not protected: that would keep the
    // surroundings from ever being learned.
    background_.BeginProtect();
    for (int i = 0; i < static_cast<int>(hands->size()); ++i) {
      const Hand& hand = (*hands)[i];
      if (hand.area <= too_big)
        background_.ProtectHand(hand, extractor_.region(i), hand.bbox.tl() - cv::Point(1, 1));
    }
    background_.Learn();
  }
  offsets_.clear();
  for (const Hand& hand : *hands) offsets_.push_back(hand.bbox.tl() - cv::Point(1, 1));
  for (Hand& hand : *hands) ToInputCoordinates(&hand);
  input_ = colour ? *input : cv::Mat();
  hands_ = colour ? hands : nullptr;
}

void HandFeatureExtractor::ConfirmHand(int index) {
  if (!hands_ || index < 0 || index >= static_cast<int>(hands_->size())) return;
  const Hand& hand = (*hands_)[index];
  // The region is at working resolution, the hand in the input's pixels.
  colour_.Learn(input_, hand, static_cast<float>(scale_), extractor_.region(index),
                offsets_[index]);
}

RegionDepth HandFeatureExtractor::Depth(int index) const {
  // The distance grid's cells (1 px margin) are shrink x shrink working pixels from the
  // region's box; working pixel centres map to the input's as in ToInputCoordinates.
  RegionDepth depth;
  depth.distance = extractor_.distance(index);
  const float s = static_cast<float>(1 / scale_);
  depth.cell = static_cast<float>(extractor_.distance_shrink(index)) * s;
  const cv::Point2f box(offsets_[index] + cv::Point(1, 1));
  depth.origin = box * s - cv::Point2f(0.5f, 0.5f) * (1 + depth.cell);
  return depth;
}

void HandFeatureExtractor::RemoveNotHands(bool background) {
  if (background) background_.Remove(&mask_);
  faces_.Remove(&mask_);
}

void HandFeatureExtractor::RememberHands(const std::vector<Hand>& hands, double too_big) {
  const SkinParams& skin = segmenter_.params();
  for (KnownHand& known : known_) ++known.age;
  known_.erase(std::remove_if(known_.begin(), known_.end(),
                              [&](const KnownHand& k) { return k.age > skin.edge_memory_frames; }),
               known_.end());
  for (const Hand& hand : hands) {
    if (ExtendedFingers(hand) < skin.edge_memory_fingers || hand.area > too_big) continue;
    const KnownHand now{hand.palm_center, hand.palm_radius, hand.area, 0, known_cut_};
    // The same hand as a known one: within that one's palm radius, twice over.
    auto same = std::find_if(known_.begin(), known_.end(), [&](const KnownHand& k) {
      return cv::norm(k.palm - now.palm) < 2 * std::max(k.radius, now.radius);
    });
    if (same != known_.end())
      *same = now;
    else if (static_cast<int>(known_.size()) < params_.hands.max_hands)
      known_.push_back(now);
  }
}

void HandFeatureExtractor::CutFromSurroundings(const cv::Mat& input, double too_big,
                                               const JoinedHand* joined, bool whole_frame,
                                               std::vector<Hand>* hands) {
  mask_.copyTo(uncut_);
  const double uncut_area = hands->front().area;
  // A known hand's region is cut alone (its box and a margin for Canny's aperture); a
  // region too large for a hand, with the whole frame.
  constexpr int kMargin = 4;
  const cv::Rect area = whole_frame || !joined
                            ? cv::Rect(0, 0, input.cols, input.rows)
                            : cv::Rect(joined->box.x - kMargin, joined->box.y - kMargin,
                                       joined->box.width + 2 * kMargin,
                                       joined->box.height + 2 * kMargin);
  segmenter_.CutEdges(input, area, &mask_);
  FindHands(input, hands);
  // What is still that big is cut again alone, with fainter edges (a hand whose outline is
  // faint against a sand or skin-coloured wall), then what is still that big is the
  // surroundings (no hand the cut leaves alone is).
  const double recut = segmenter_.params().edge_recut_scale;
  bool recut_any = false;
  for (const Hand& hand : *hands) {
    if (recut <= 0 || hand.area <= too_big) continue;
    recut_region_.create(mask_.size(), CV_8UC1);
    SetZero(&recut_region_);
    cv::drawContours(recut_region_, std::vector<std::vector<cv::Point>>{hand.contour}, 0,
                     cv::Scalar(255), cv::FILLED);
    cv::bitwise_and(recut_region_, mask_, recut_region_);
    cv::subtract(mask_, recut_region_, mask_);
    const cv::Rect box(hand.bbox.x - kMargin, hand.bbox.y - kMargin, hand.bbox.width + 2 * kMargin,
                       hand.bbox.height + 2 * kMargin);
    segmenter_.CutEdges(input, box, &recut_region_, recut);
    cv::bitwise_or(mask_, recut_region_, mask_);
    recut_any = true;
  }
  if (recut_any) FindHands(input, hands);
  for (const Hand& hand : *hands)
    if (hand.area > too_big)
      cv::drawContours(mask_, std::vector<std::vector<cv::Point>>{hand.contour}, 0, cv::Scalar(0),
                       cv::FILLED);
  // The cut took edge_width px off every outline and notched it where a crease met it:
  // each hand kept is closed by edge_close px and grows back by edge_width into the skin
  // of the uncut mask, alone in a fresh mask, so it keeps its outline.
  const int w = segmenter_.params().edge_width;
  FindHands(input, hands);
  SetZero(&mask_);
  for (int i = 0; i < static_cast<int>(hands->size()); ++i) {
    const cv::Mat& region = extractor_.region(i);
    const int c = segmenter_.params().edge_close, m = w + c;
    cv::Mat grown = GrowView(&grown_storage_, region.rows + 2 * m, region.cols + 2 * m, CV_8UC1);
    SetZero(&grown);
    region.copyTo(grown(cv::Rect(m, m, region.cols, region.rows)));
    if (c > 0) SquareClose(c, &grown, &scratch_);
    if (w > 0) SquareDilate(w, &grown, &scratch_);
    const cv::Point origin = (*hands)[i].bbox.tl() - cv::Point(1 + m, 1 + m);
    for (int y = std::max(0, -origin.y); y < std::min(grown.rows, mask_.rows - origin.y); ++y) {
      const uint8_t* g = grown.ptr<uint8_t>(y);
      const uint8_t* skin = uncut_.ptr<uint8_t>(y + origin.y);
      uint8_t* out = mask_.ptr<uint8_t>(y + origin.y);
      for (int x = std::max(0, -origin.x); x < std::min(grown.cols, mask_.cols - origin.x); ++x)
        if (g[x] && skin[x + origin.x]) out[x + origin.x] = 255;
    }
  }
  FindHands(input, hands);
  if (joined) {
    // The known hand tells what the cut should leave: a piece at its palm about its size,
    // which shows more of the hand's five fingers than the region did, unless the region
    // was clearly more than the hand. A lone hand whose area grew a little is cut only along
    // its creases: it keeps its region.
    const SkinParams& skin = segmenter_.params();
    const KnownHand& known = joined->known;
    const bool grown = joined->area > skin.edge_memory_joined * known.area;
    bool whole = false;
    for (const Hand& hand : *hands)
      whole |= hand.area >= skin.edge_memory_keep * known.area &&
               cv::norm(hand.palm_center - known.palm) < 2 * known.radius &&
               (grown || (joined->fingers < kFingers && ExtendedFingers(hand) > joined->fingers));
    if (!whole) {
      uncut_.copyTo(mask_);
      FindHands(input, hands);
    }
    known_cut_ = whole;
    return;
  }
  // A cut that parted little from the largest region parted no room from it: only its own
  // creases, which are better left whole.
  const double share = segmenter_.params().edge_undo_share;
  if (share < 1 && uncut_area <= too_big &&
      (hands->empty() || hands->front().area >= share * uncut_area)) {
    uncut_.copyTo(mask_);
    FindHands(input, hands);
  }
}

void HandFeatureExtractor::FindHands(const cv::Mat& input, std::vector<Hand>* hands) {
  extractor_.Process(mask_, hands);
  for (int i = 0; i < static_cast<int>(hands->size()); ++i) {
    Hand& hand = (*hands)[i];
    fingertips_.Process(extractor_.region(i), input.size(), hand, &hand.fingertips);
    hand.cut_fingers = fingertips_.cut_fingers();
    for (int k = 0; k < hand.cut_fingers; ++k) hand.cut_finger_ends[k] = fingertips_.cut_finger_end(k);
    // A narrower gesture cone admits more contour points only where the wider one hid
    // some beyond it (half a degree spared for rounding); else its tips are the same.
    // (The gesture's tips also keep the fingers the border cuts.)
    const bool same_tips =
        hand.cut_fingers == 0 &&
        params_.gesture_wrist_exclusion_deg <= params_.fingertips.wrist_exclusion_deg &&
        fingertips_.widest_hidden_deg() < params_.gesture_wrist_exclusion_deg - 0.5;
    if (same_tips)
      hand.gesture_fingertips = hand.fingertips;
    else
      gesture_fingertips_.Process(extractor_.region(i), input.size(), hand,
                                  &hand.gesture_fingertips);
  }
  identifier_.Process(hands);
  for (Hand& hand : *hands) identifier_.IdentifyFingers(hand, &hand.gesture_fingertips);
}

void HandFeatureExtractor::ToInputCoordinates(Hand* hand) const {
  if (scale_ == 1) return;
  const float s = static_cast<float>(1 / scale_);
  // Pixel centres map as (x + 0.5) / s - 0.5 between integer scalings.
  auto map = [&](cv::Point2f p) {
    return (p + cv::Point2f(0.5f, 0.5f)) * s - cv::Point2f(0.5f, 0.5f);
  };
  for (cv::Point& p : hand->contour)
    p = cv::Point(cvRound((p.x + 0.5f) * s - 0.5f), cvRound((p.y + 0.5f) * s - 0.5f));
  hand->bbox = cv::Rect(cvRound(hand->bbox.x * s), cvRound(hand->bbox.y * s),
                        std::max(1, cvRound(hand->bbox.width * s)),
                        std::max(1, cvRound(hand->bbox.height * s)));
  hand->area *= s * s;
  hand->palm_center = map(hand->palm_center);
  hand->palm_radius *= s;
  for (int k = 0; k < hand->cut_fingers; ++k) hand->cut_finger_ends[k] = map(hand->cut_finger_ends[k]);
  for (auto* tips : {&hand->fingertips, &hand->gesture_fingertips}) {
    for (Fingertip& tip : *tips) {
      tip.position = map(tip.position);
      tip.width *= s;
    }
  }
}

}  // namespace handar
