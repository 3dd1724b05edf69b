// Fingertip tracking across frames. Each new set of tips is matched to the tracked set
// by the displacement-minimising assignment of eq. 5 of 004, displacements taken
// relative to the palm centre so a moving hand does not look like moving fingers.
// Pairs that moved more than a bound (MRTouch 3.4) are not matched; unmatched tips are
// births with new ids and unmatched tracks die after a few missed frames (Katz 5.3).
// Output positions pass a One Euro filter against jitter.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "core/params.h"
#include "core/types.h"
#include "vision/one_euro.h"

namespace handar {

struct FingertipTrackerParams {
  double max_displacement = 0.9;  // movement bound per frame, in palm radii
  int max_missed_frames = 2;      // a track survives this many frames unseen
  double hand_max_jump = 2.5;     // a hand's palm moves at most this many radii per frame
  double filter_min_cutoff_hz = 1.5;
  double filter_beta = 0.01;  // per px/s
  double filter_derivative_cutoff_hz = 1.0;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("max_displacement", self.max_displacement, RealRange{0.01, 10},
      "largest fingertip move per frame relative to the palm, palm radii");
    v("max_missed_frames", self.max_missed_frames, IntRange{0, 1000},
      "frames a fingertip may go unseen before its id dies");
    v("hand_max_jump", self.hand_max_jump, RealRange{0.1, 100},
      "largest palm move per frame that is the same hand, palm radii");
    v("filter_min_cutoff_hz", self.filter_min_cutoff_hz, RealRange{0.01, 100},
      "One Euro cut-off at rest");
    v("filter_beta", self.filter_beta, RealRange{0, 10}, "One Euro speed coefficient");
    v("filter_derivative_cutoff_hz", self.filter_derivative_cutoff_hz, RealRange{0.01, 100},
      "One Euro derivative cut-off");
  }
  OneEuroParams one_euro() const {
    return {filter_min_cutoff_hz, filter_beta, filter_derivative_cutoff_hz};
  }
};

// Tracks the fingertips of one hand.
class FingertipTracker {
 public:
  static constexpr int kMaxTips = kMaxFingertips;

  explicit FingertipTracker(const FingertipTrackerParams& params);

  // Assigns ids to hand->fingertips and replaces their positions by filtered ones.
  // t: frame timestamp, seconds.
  void Process(double t, Hand* hand);
  void Reset();
  // As newly constructed (ids from 0 again), keeping the track storage.
  void Restart();

 private:
  struct Track {
    int id;
    cv::Point2f relative;  // tip - palm centre at the last sighting
    int missed = 0;
    OneEuroFilter x, y;
  };
  // Best assignment of tips to tracks, eq. 5 with gating: match[k] = track index or -1.
  void Assign(const Hand& hand, std::array<int, kMaxTips>* match) const;

  FingertipTrackerParams params_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
};

// Tracks up to two hands: each new hand continues the nearest previous hand of the
// same side (or any side when unknown) within a jump bound, keeping its fingertip ids.
// A hand that is lost leaves its slot (and its tracker's storage) for the next new hand,
// so hands coming and going allocate nothing.
class HandTracker {
 public:
  explicit HandTracker(const FingertipTrackerParams& params);

  void Process(double t, std::vector<Hand>* hands);
  void Reset();

 private:
  struct TrackedHand {
    cv::Point2f palm_center;
    float palm_radius = 0;
    HandSide side = HandSide::kUnknown;
    FingertipTracker fingertips;
    bool seen = false;
  };
  FingertipTrackerParams params_;
  std::vector<TrackedHand> hands_;  // the first live_ are tracked hands, oldest first
  size_t live_ = 0;
};

}  // namespace handar
