// Scoring the vision stages against synthetic ground truth: detected fingertips matched to
// the true tips of extended, visible fingers, palm-centre error, and tracking id swaps
// over a sequence. Shared by tests/synth and the bench/eval_synth evaluation.
#pragma once

#include <array>
#include <vector>

#include "core/types.h"
#include "synth/scene_generator.h"

namespace handar {

struct FrameScore {
  int expected = 0;  // true tips of extended, visible fingers (not on the image border)
  int matched = 0;   // of those, tips with a detection within the gate
  int spurious = 0;  // detections matched to no true tip
  std::vector<double> tip_errors_px;                  // one per matched tip
  std::array<int, 5> matched_id{-1, -1, -1, -1, -1};  // detection id per true finger, -1 none
  std::array<bool, 5> matched_truth{};                // the true finger was matched
  std::array<cv::Point2d, 5> matched_position;        // its position (valid when matched)
  double palm_error_px = -1;                          // -1: no hand detected near the true palm
  bool hand_found = false;
  int hand_index = -1;  // the detected hand scored (nearest the true palm), -1: none
};

// Scores `detected` (hands of one frame) against `truth`: the detected hand nearest the
// true palm (within 3 palm radii), its tips matched to the true tips greedily by distance
// within `gate_radii` palm radii. Tips within `border_px` of the image edge are not
// expected (the detector rejects tips on the border by design).
FrameScore ScoreFrame(const std::vector<Hand>& detected, const HandTruth& truth,
                      const CameraIntrinsics& camera, double gate_radii = 0.6,
                      double border_px = 4);

// Accumulates frame scores of one sequence: detection rate, error percentiles, and id
// swaps (a true finger matched, on consecutive sightings, to a different id than before).
class SequenceScore {
 public:
  void Add(const FrameScore& frame);
  // The frames added next are another sequence: ids are not compared across the break.
  void NewSequence() { last_id_.fill(-1); }
  int frames() const { return frames_; }
  int expected() const { return expected_; }
  int matched() const { return matched_; }
  int spurious() const { return spurious_; }
  int id_swaps() const { return id_swaps_; }
  int frames_with_swaps() const { return frames_with_swaps_; }
  int hands_found() const { return hands_found_; }
  double detection_rate() const { return expected_ > 0 ? double(matched_) / expected_ : 0; }
  // Percentile q in [0, 1] of the matched tips' errors (px); 0 without matches.
  double TipErrorPercentile(double q) const;
  double PalmErrorPercentile(double q) const;

 private:
  int frames_ = 0, expected_ = 0, matched_ = 0, spurious_ = 0, id_swaps_ = 0, hands_found_ = 0;
  int frames_with_swaps_ = 0;
  std::vector<double> tip_errors_, palm_errors_;
  std::array<int, 5> last_id_{-1, -1, -1, -1, -1};
};

}  // namespace handar
