// The marker pose judged against the truth, frame by frame, and counted over groups of
// frames: what `eval-pose` reports over scene folders and over a pool of photos. A flip
// is a tracked frame more than kFlipDeg off the true rotation; rotation figures are the
// median and the 90th and 99th percentiles over tracked frames in view.
#pragma once

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "vision/camera_model.h"
#include "vision/hand_pose.h"

namespace handar {

inline constexpr double kFlipDeg = 30;

// One frame of one run under one config.
struct PoseFrame {
  bool in_view = false;    // some of the marker hand is in the image
  bool full_view = false;  // its five fingertips and palm centre are
  PoseState state = PoseState::kLost;
  double rotation_deg = -1;  // of the drawn pose (tracked or held); -1: none
  double translation_rel = 0;  // translation error / camera distance
  double anchor_px = 0;        // the hand frame's origin, projected, from the true one
  cv::Point2d anchor;          // ... and where it is drawn
};

// The true pose of the marker hand in a frame, and how much of it is in view.
struct PoseTruth {
  cv::Vec3d rvec, tvec;
  cv::Point2d palm_2d;                       // the hand frame's origin in the image
  std::array<cv::Point2d, 5> fingertips_2d;  // thumb→little
  bool in_view = false;
};

// The drawn pose of `pose` against `truth` (`camera`: the frame's camera).
PoseFrame JudgePose(const HandPose& pose, const PoseTruth& truth, const CameraModel& camera);

// Counts of a group of frames (all, a sequence kind, a skin tone, a photo, a scene).
struct PoseTally {
  int runs = 0, in_view = 0, full_view = 0;
  int tracked = 0;     // in view, with a measured pose
  int held = 0;        // in view, with the last good pose held
  int drawn_full = 0;  // fully in view, tracked or held
  int flips = 0;       // tracked frames more than kFlipDeg off the truth
  int held_flips = 0;  // held frames more than kFlipDeg off
  int drawn_out = 0;   // a pose drawn with the hand out of view
  int events = 0;      // lost and found events after the first acquisition
  // Spells of the hand fully in view that begin without a tracked pose (the hand comes
  // back into view, or starts a run), and those of them tracked within their first three
  // frames.
  int comebacks = 0, quick_comebacks = 0;
  std::vector<double> rotation, translation, anchor;  // tracked frames in view
  // Per run of at least 10 tracked frames in view: the RMS motion of the drawn anchor about
  // its mean, px (for a still hand, its jitter).
  std::vector<double> anchor_motion;

  void Add(const PoseTally& o);
};

// The counts of one run's frames, in order.
PoseTally TallyRun(const std::vector<PoseFrame>& frames);

nlohmann::ordered_json PoseTallyJson(const PoseTally& t);

// A markdown table: one row per group, under a header naming `what`.
void PoseTableRows(const std::string& what, const std::map<std::string, PoseTally>& groups,
                   std::ostringstream* table);

}  // namespace handar
